// The one JS camera module: docs/rendering.md "Camera", the same computation as
// server/src/render/camera.cpp (GeographicLib WGS84 geodetic → ECEF, GLM lookAtRH and
// perspectiveRH_NO), in doubles until the GL upload. Keep the two identical: the
// reference test compares pictures of both runners pixel by pixel.
// Matrices are Float64Array(16), column-major (element [col * 4 + row]).

import { multiply } from './mat4.js';

// Re-exported: callers of the camera module compose matrices with the one multiply.
export { multiply };

const A = 6378137.0;             // WGS84 semi-major axis
const F = 1 / 298.257223563;     // WGS84 flattening
const E2 = F * (2 - F);
const DEG = Math.PI / 180;

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const normalize = (a) => { const l = Math.hypot(a[0], a[1], a[2]); return [a[0] / l, a[1] / l, a[2] / l]; };

// Degrees, metres (ellipsoidal) → ECEF metres.
export function geodeticToEcef(lon, lat, height) {
  const phi = lat * DEG, lam = lon * DEG;
  const s = Math.sin(phi), c = Math.cos(phi);
  const n = A / Math.sqrt(1 - E2 * s * s);
  return [(n + height) * c * Math.cos(lam), (n + height) * c * Math.sin(lam), (n * (1 - E2) + height) * s];
}

// Inverse of a rigid matrix (rotation + translation), e.g. root.transform.
export function invertRigid(m) {
  const r = new Float64Array(16);
  for (let c = 0; c < 3; c++) for (let k = 0; k < 3; k++) r[c * 4 + k] = m[k * 4 + c];
  for (let k = 0; k < 3; k++) r[12 + k] = -(r[k] * m[12] + r[4 + k] * m[13] + r[8 + k] * m[14]);
  r[15] = 1;
  return r;
}

export function transformPoint(m, p) {
  return [
    m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12],
    m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
    m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14],
  ];
}

// GLM lookAtRH: camera looks down -Z.
export function lookAt(eye, centre, up) {
  const f = normalize(sub(centre, eye));
  const s = normalize(cross(f, up));
  const u = cross(s, f);
  const m = new Float64Array(16);
  m[0] = s[0]; m[4] = s[1]; m[8] = s[2];
  m[1] = u[0]; m[5] = u[1]; m[9] = u[2];
  m[2] = -f[0]; m[6] = -f[1]; m[10] = -f[2];
  m[12] = -dot(s, eye); m[13] = -dot(u, eye); m[14] = dot(f, eye);
  m[15] = 1;
  return m;
}

// GLM perspectiveRH_NO (OpenGL clip space, z in [-1, 1]); fovY in radians.
export function perspective(fovY, aspect, near, far) {
  const t = Math.tan(fovY / 2);
  const m = new Float64Array(16);
  m[0] = 1 / (aspect * t);
  m[5] = 1 / t;
  m[10] = -(far + near) / (far - near);
  m[11] = -1;
  m[14] = -(2 * far * near) / (far - near);
  return m;
}

// Points at infinity project to depth 1 - INFINITE_EPSILON (server/src/render/camera.h).
export const INFINITE_EPSILON = 1 / 1048576;

// GLM tweakedInfinitePerspective: perspective() without a far plane (Everitt &
// Kilgard 2002), so shadow volumes extruded to infinity project with the scene's matrix.
export function infinitePerspective(fovY, aspect, near, epsilon = INFINITE_EPSILON) {
  const t = Math.tan(fovY / 2);
  const m = new Float64Array(16);
  m[0] = 1 / (aspect * t);
  m[5] = 1 / t;
  m[10] = epsilon - 1;
  m[11] = -1;
  m[14] = (epsilon - 2) * near;
  return m;
}

// Inverse of a perspective() or infinitePerspective() matrix, in closed form.
export function inversePerspective(p) {
  const m = new Float64Array(16);
  m[0] = 1 / p[0];
  m[5] = 1 / p[5];
  m[11] = 1 / p[14];
  m[14] = -1;
  m[15] = p[10] / p[14];
  return m;
}

// forward/right/up of docs/rendering.md "Camera" step 2 (degrees in).
export function cameraAxes(heading, pitch) {
  const h = heading * DEG, p = pitch * DEG;
  const forward = [Math.sin(h) * Math.cos(p), Math.cos(h) * Math.cos(p), Math.sin(p)];
  const right = Math.abs(Math.abs(pitch) - 90) < 1e-9 ? [Math.cos(h), -Math.sin(h), 0] : normalize(cross(forward, [0, 0, 1]));
  return { forward, right, up: cross(right, forward) };
}

// Frame camera for a root-frame camera {eye: [x, y, z], heading, pitch, fov (degrees)}
// and a width × height viewport: steps 2-4 of docs/rendering.md.
export function cameraAt(cam, width, height) {
  const fov = cam.fov ?? 45;
  const { forward, right, up } = cameraAxes(cam.heading, cam.pitch);
  const eye = [cam.eye[0], cam.eye[1], cam.eye[2]];
  const view = lookAt(eye, [eye[0] + forward[0], eye[1] + forward[1], eye[2] + forward[2]], up);
  const near = Math.max(1, eye[2] / 1000);
  const far = near * 1e5;
  const w = Math.max(1, width), h = Math.max(1, height);
  const projection = infinitePerspective(fov * DEG, w / h, near);  // `far` only shades
  return {
    eye, forward, right, up, view, projection,
    inverseProjection: inversePerspective(projection),
    clip: multiply(projection, view),
    near, far, fov, width: w, height: h, viewport: [w, h],
  };
}

// Root-frame eye of a geodetic camera: inverse(root.transform) * ECEF (step 1).
export function eyeFromGeodetic(lon, lat, height, rootTransform) {
  return transformPoint(invertRigid(rootTransform), geodeticToEcef(lon, lat, height));
}

// Frame camera for {lon, lat, height, heading, pitch, fov}.
export function cameraFromGeodetic(geo, rootTransform, width, height) {
  const eye = eyeFromGeodetic(geo.lon, geo.lat, geo.height, rootTransform);
  return cameraAt({ eye, heading: geo.heading ?? 0, pitch: geo.pitch ?? -45, fov: geo.fov ?? 45 }, width, height);
}

// glTF y-up → 3D Tiles z-up: (x, y, z) → (x, -z, y).
export const Y_UP_TO_Z_UP = Float64Array.from([1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1]);
