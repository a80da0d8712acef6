// client/src/core/controls.js: the ground point under the cursor stays under the
// cursor while panning, the orbit pivot stays fixed on screen, zoom moves toward
// the cursor, pitch and height stay bounded.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { pan, orbit, zoom, pixelRay, intersectGround, cameraAxes, frameBox, groundPointUnder, PITCH_MIN, PITCH_MAX, MIN_EYE_HEIGHT } from '../../client/src/core/controls.js';
import { lookAt, perspective, multiply, transformPoint } from '../../client/src/core/mat4.js';

const vp = { width: 800, height: 600 };
const cam0 = { eye: [100, -500, 400], heading: 20, pitch: -40, fov: 45 };
const close = (a, b, tol, msg) => assert.ok(Math.abs(a - b) <= tol, `${msg}: ${a} vs ${b}`);

// Projects a root-frame point to pixels with an independent view/projection
// (lookAt + perspective), so the controls' ray math is checked against the GL form.
function project(cam, p) {
  const { forward, up } = cameraAxes(cam);
  const view = lookAt(cam.eye, cam.eye.map((v, i) => v + forward[i]), up);
  const proj = perspective((cam.fov * Math.PI) / 180, vp.width / vp.height, 1, 1e5);
  const ndc = transformPoint(multiply(proj, view), p);
  return { x: ((ndc[0] + 1) / 2) * vp.width, y: ((1 - ndc[1]) / 2) * vp.height };
}

test('pixel rays agree with lookAt/perspective projection', () => {
  for (const [x, y] of [[400, 300], [10, 20], [790, 590], [123, 456]]) {
    const hit = intersectGround(pixelRay(cam0, x, y, vp.width, vp.height));
    const back = project(cam0, hit);
    close(back.x, x, 1e-6, 'x'); close(back.y, y, 1e-6, 'y');
  }
});

test('pan keeps the grabbed ground point under the cursor', () => {
  const from = { x: 300, y: 400 }, to = { x: 520, y: 330 };
  const grabbed = groundPointUnder(cam0, from.x, from.y, vp);
  const cam = pan(cam0, from, to, vp);
  const p = project(cam, grabbed);
  close(p.x, to.x, 1e-6, 'x'); close(p.y, to.y, 1e-6, 'y');
  assert.equal(cam.eye[2], cam0.eye[2]);
  assert.equal(cam.heading, cam0.heading);
  assert.equal(cam.pitch, cam0.pitch);
});

test('pan above the horizon still moves, horizontally', () => {
  const cam = { ...cam0, pitch: -3 };
  const moved = pan(cam, { x: 400, y: 5 }, { x: 450, y: 20 }, vp);
  assert.notDeepEqual(moved.eye, cam.eye);
  assert.equal(moved.eye[2], cam.eye[2]);
});

test('orbit turns heading and pitch around the pivot, which stays on screen', () => {
  const pivotPx = { x: 500, y: 350 };
  const pivot = groundPointUnder(cam0, pivotPx.x, pivotPx.y, vp);
  const cam = orbit(cam0, pivot, 35, -15);
  close(cam.heading, 55, 1e-9, 'heading');
  close(cam.pitch, -55, 1e-9, 'pitch');
  const p = project(cam, pivot);
  close(p.x, pivotPx.x, 1e-6, 'x'); close(p.y, pivotPx.y, 1e-6, 'y');
  close(Math.hypot(...cam.eye.map((v, i) => v - pivot[i])), Math.hypot(...cam0.eye.map((v, i) => v - pivot[i])), 1e-6, 'distance');
});

test('orbit clamps pitch and keeps the eye above ground', () => {
  const pivot = groundPointUnder(cam0, 400, 300, vp);
  assert.equal(orbit(cam0, pivot, 0, -200).pitch, PITCH_MIN);
  const up = orbit(cam0, pivot, 0, 200);
  assert.ok(up.pitch <= PITCH_MAX);
  assert.ok(up.eye[2] >= MIN_EYE_HEIGHT - 1e-9);
  const h = orbit(cam0, pivot, -400, 0).heading;
  assert.ok(h >= 0 && h < 360);
});

test('straight down: heading uses the documented right vector', () => {
  const { right } = cameraAxes({ heading: 90, pitch: -90 });
  close(right[0], 0, 1e-12, 'rx'); close(right[1], -1, 1e-12, 'ry');
});

test('zoom moves toward the ground point under the cursor and stops above ground', () => {
  const px = { x: 200, y: 450 };
  const target = groundPointUnder(cam0, px.x, px.y, vp);
  const cam = zoom(cam0, px.x, px.y, vp, 0.5);
  const d0 = Math.hypot(...cam0.eye.map((v, i) => v - target[i]));
  const d1 = Math.hypot(...cam.eye.map((v, i) => v - target[i]));
  close(d1, d0 / 2, 1e-6, 'half distance');
  const p = project(cam, target);
  close(p.x, px.x, 1e-6, 'x'); close(p.y, px.y, 1e-6, 'y');
  let c = cam0;
  for (let i = 0; i < 100; i++) c = zoom(c, px.x, px.y, vp, 0.5);
  assert.ok(c.eye[2] >= MIN_EYE_HEIGHT - 1e-9);
  const out = zoom(cam0, 400, 300, vp, 1.5);
  assert.ok(out.eye[2] > cam0.eye[2]);
});

test('frameBox looks at the box centre from the documented distance', () => {
  const box = { center: [50, -20, 15], axes: [[1000, 0, 0], [0, 600, 0], [0, 0, 15]] };
  const cam = frameBox(box, { fov: 45 });
  assert.equal(cam.heading, 0); assert.equal(cam.pitch, -45);
  const hit = intersectGround(pixelRay(cam, 400, 300, 800, 600));
  close(hit[0], 50, 1e-6, 'x'); close(hit[1], -20, 1e-6, 'y');
  close(Math.hypot(...cam.eye.map((v, i) => v - hit[i])), (0.6 * 2000) / Math.tan(Math.PI / 8), 1e-6, 'distance');
});

test('controls axes equal camera.js axes', async () => {
  const camera = await import('../../client/src/core/camera.js');
  for (const [h, p] of [[0, -45], [123, -10], [300, -90], [45, -89.999]]) {
    const a = cameraAxes({ heading: h, pitch: p });
    const b = camera.cameraAxes(h, p);
    for (const k of ['forward', 'right', 'up']) for (let i = 0; i < 3; i++) close(a[k][i], b[k][i], 1e-12, `${k}[${i}] at ${h}/${p}`);
  }
});
