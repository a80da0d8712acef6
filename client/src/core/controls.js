// Map-like camera controls as pure functions on a root-frame camera
// {eye: [x, y, z] (root frame, z up, metres), heading, pitch, fov (degrees)},
// with directions exactly as docs/rendering.md "Camera" step 2. The viewer turns
// it into {lon, lat, height, ...} with client/src/core/camera.js.
//   left-drag  → pan: the ground point under the cursor stays under the cursor
//   right-drag → orbit heading + pitch around the ground point under the cursor
//   wheel      → zoom toward the ground point under the cursor
// No DOM, no GL: tested in node.

export const PITCH_MIN = -90;
export const PITCH_MAX = -3; // never level or upward: the map stays in view
export const MIN_EYE_HEIGHT = 3; // metres above the ground plane
export const MAX_DISTANCE = 2e5;

const DEG = Math.PI / 180;
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const normalize = (a) => scale(a, 1 / (Math.hypot(a[0], a[1], a[2]) || 1));
const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));

// forward/right/up of docs/rendering.md "Camera" step 2.
export function cameraAxes(cam) {
  const h = cam.heading * DEG;
  const p = cam.pitch * DEG;
  const forward = [Math.sin(h) * Math.cos(p), Math.cos(h) * Math.cos(p), Math.sin(p)];
  let right;
  if (Math.abs(Math.cos(p)) < 1e-9) right = [Math.cos(h), -Math.sin(h), 0];
  else right = normalize(cross(forward, [0, 0, 1]));
  const up = cross(right, forward);
  return { forward, right, up };
}

// Ray through pixel (x, y) (CSS px, origin top-left) of a width × height viewport.
export function pixelRay(cam, x, y, width, height) {
  const { forward, right, up } = cameraAxes(cam);
  const t = Math.tan((cam.fov * DEG) / 2);
  const nx = (2 * x) / width - 1;
  const ny = 1 - (2 * y) / height;
  const dir = normalize(add(forward, add(scale(right, nx * t * (width / height)), scale(up, ny * t))));
  return { origin: [...cam.eye], dir };
}

// Intersection of a ray with the horizontal plane z = groundZ, or null when the ray
// points away from it (or hits it farther than maxDistance).
export function intersectGround(ray, groundZ = 0, maxDistance = MAX_DISTANCE) {
  const dz = ray.dir[2];
  if (Math.abs(dz) < 1e-9) return null;
  const s = (groundZ - ray.origin[2]) / dz;
  if (s <= 0 || s > maxDistance) return null;
  return add(ray.origin, scale(ray.dir, s));
}

function withEye(cam, eye) {
  return { ...cam, eye };
}

// Ground point under a pixel, falling back to a point `height` along the ray
// when the pixel shows sky (so controls never get stuck).
export function groundPointUnder(cam, x, y, viewport, groundZ = 0) {
  const ray = pixelRay(cam, x, y, viewport.width, viewport.height);
  const hit = intersectGround(ray, groundZ);
  if (hit) return hit;
  const d = Math.max(cam.eye[2] - groundZ, 10);
  return add(ray.origin, scale(ray.dir, d));
}

// Pan: move the eye horizontally so that the ground point under `from` ends up
// under `to`. Keeps heading, pitch and height.
export function pan(cam, from, to, viewport, groundZ = 0) {
  const a = intersectGround(pixelRay(cam, from.x, from.y, viewport.width, viewport.height), groundZ);
  const b = intersectGround(pixelRay(cam, to.x, to.y, viewport.width, viewport.height), groundZ);
  let delta;
  if (a && b) {
    delta = sub(a, b);
  } else {
    // Above the horizon: move proportionally to height, in the view's ground axes.
    const { right } = cameraAxes(cam);
    const fwd = normalize([right[1], -right[0], 0]);
    const k = (Math.max(cam.eye[2] - groundZ, 10) * 2) / viewport.height;
    delta = add(scale(right, -(to.x - from.x) * k), scale(fwd, (to.y - from.y) * k));
  }
  delta[2] = 0;
  return withEye(cam, add(cam.eye, delta));
}

function rotateAboutAxis(v, axis, angle) {
  // Rodrigues' rotation formula; axis is a unit vector.
  const c = Math.cos(angle), s = Math.sin(angle);
  const kxv = cross(axis, v);
  const kdv = dot(axis, v);
  return [0, 1, 2].map((i) => v[i] * c + kxv[i] * s + axis[i] * kdv * (1 - c));
}

// Orbit: turn heading by dHeading and pitch by dPitch (degrees) around `pivot`
// (root frame); the pivot stays at the same place on screen. Pitch is clamped to
// [PITCH_MIN, PITCH_MAX]; the eye never goes below MIN_EYE_HEIGHT over the pivot's plane.
export function orbit(cam, pivot, dHeading, dPitch, groundZ = 0) {
  const pitch = clamp(cam.pitch + dPitch, PITCH_MIN, PITCH_MAX);
  let dp = pitch - cam.pitch;
  let offset = sub(cam.eye, pivot);
  // Heading clockwise from north = rotation by -dHeading about +z (counter-clockwise positive).
  offset = rotateAboutAxis(offset, [0, 0, 1], -dHeading * DEG);
  const turned = { ...cam, heading: normalizeHeading(cam.heading + dHeading) };
  // Pitch about the (new) right axis: forward → forward cos θ + up sin θ.
  const { right } = cameraAxes(turned);
  let rotated = rotateAboutAxis(offset, right, dp * DEG);
  // Keep the eye above ground: shrink the pitch change until it is.
  for (let i = 0; i < 20 && pivot[2] + rotated[2] < groundZ + MIN_EYE_HEIGHT && dp !== 0; i++) {
    dp /= 2;
    rotated = rotateAboutAxis(offset, right, dp * DEG);
  }
  if (pivot[2] + rotated[2] < groundZ + MIN_EYE_HEIGHT) { dp = 0; rotated = offset; }
  return { ...turned, pitch: cam.pitch + dp, eye: add(pivot, rotated) };
}

export function normalizeHeading(h) {
  const r = h % 360;
  return r < 0 ? r + 360 : r;
}

// Zoom toward the ground point under the cursor: the eye moves along the line to
// that point, distance × factor (factor < 1 zooms in). Bounded by MIN_EYE_HEIGHT and
// MAX_DISTANCE.
export function zoom(cam, x, y, viewport, factor, groundZ = 0) {
  const target = groundPointUnder(cam, x, y, viewport, groundZ);
  const offset = sub(cam.eye, target);
  const dist = Math.hypot(...offset);
  let f = factor;
  if (dist * f > MAX_DISTANCE) f = MAX_DISTANCE / dist;
  let eye = add(target, scale(offset, f));
  const minZ = groundZ + MIN_EYE_HEIGHT;
  if (eye[2] < minZ && offset[2] > 0) {
    // Stop where the eye reaches the minimum height along the same line.
    const s = (minZ - target[2]) / offset[2];
    eye = add(target, scale(offset, Math.max(s, 0)));
  }
  return withEye(cam, eye);
}

// Wheel delta (px, positive = scroll down = zoom out) → distance factor.
export function wheelFactor(deltaY) {
  return Math.exp(clamp(deltaY, -500, 500) * 0.0015);
}

// Drag in pixels → orbit angles (degrees): a full viewport width turns 180°.
export function dragToOrbit(dx, dy, viewport) {
  return { dHeading: (dx / viewport.width) * 180, dPitch: (dy / viewport.height) * 90 };
}

// A camera that frames a bounding box (root frame {center, axes}) —
// docs/rendering.md bbox camera: heading 0, pitch -45, distance 0.6 * side / tan(fov/2).
export function frameBox(box, { fov = 45, heading = 0, pitch = -45 } = {}) {
  const ext = [0, 1].map((i) => 2 * box.axes.reduce((s, a) => s + Math.abs(a[i]), 0));
  const side = Math.max(ext[0], ext[1], 1);
  const distance = (0.6 * side) / Math.tan((fov * DEG) / 2);
  const cam = { eye: [0, 0, 0], heading, pitch, fov };
  const { forward } = cameraAxes(cam);
  const centre = [box.center[0], box.center[1], box.center[2] - box.axes.reduce((s, a) => s + Math.abs(a[2]), 0)];
  cam.eye = sub(centre, scale(forward, distance));
  return cam;
}
