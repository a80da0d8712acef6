// client/src/core/camera.js: the formulas of docs/rendering.md "Camera" (the same
// numbers as tests/server/render_camera.test.cpp checks for camera.cpp).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { geodeticToEcef, invertRigid, multiply, cameraAt, cameraFromGeodetic, transformPoint, Y_UP_TO_Z_UP } from '../../client/src/core/camera.js';

const near = (a, b, eps, what) => assert.ok(Math.abs(a - b) <= eps, `${what}: ${a} vs ${b}`);

test('geodetic → ECEF on the equator and the pole', () => {
  const e = geodeticToEcef(0, 0, 0);
  near(e[0], 6378137, 1e-6, 'x');
  near(geodeticToEcef(0, 90, 100)[2], 6356752.314245 + 100, 1e-3, 'z');
});

test('invertRigid', () => {
  const m = Float64Array.from([0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1]);
  const i = multiply(invertRigid(m), m);
  for (let k = 0; k < 16; k++) near(i[k], k % 5 === 0 ? 1 : 0, 1e-12, `[${k}]`);
});

test('forward maps to -Z, near/far from the eye height', () => {
  const c = cameraAt({ eye: [0, 0, 3000], heading: 90, pitch: -30, fov: 45 }, 200, 100);
  const ahead = transformPoint(c.view, [c.eye[0] + 10 * c.forward[0], c.eye[1] + 10 * c.forward[1], c.eye[2] + 10 * c.forward[2]]);
  near(ahead[0], 0, 1e-9, 'x');
  near(ahead[1], 0, 1e-9, 'y');
  near(ahead[2], -10, 1e-9, 'z');
  assert.equal(c.near, 3);
  assert.equal(c.far, 3e5);
  const id = multiply(c.inverseProjection, c.projection);
  for (let k = 0; k < 16; k++) near(id[k], k % 5 === 0 ? 1 : 0, 1e-9, `P⁻¹P[${k}]`);
  const down = cameraAt({ eye: [0, 0, 500], heading: 0, pitch: -90, fov: 45 }, 100, 100);
  assert.ok(transformPoint(down.view, [0, 100, 0])[1] > 0, 'north is up in a straight-down view');
});

test('geodetic camera over an ENU root frame sits where it should', () => {
  const lon = (25 * Math.PI) / 180, lat = (60 * Math.PI) / 180;
  const o = geodeticToEcef(25, 60, 0);
  const east = [-Math.sin(lon), Math.cos(lon), 0];
  const north = [-Math.sin(lat) * Math.cos(lon), -Math.sin(lat) * Math.sin(lon), Math.cos(lat)];
  const up = [Math.cos(lat) * Math.cos(lon), Math.cos(lat) * Math.sin(lon), Math.sin(lat)];
  const root = Float64Array.from([...east, 0, ...north, 0, ...up, 0, ...o, 1]);
  const c = cameraFromGeodetic({ lon: 25, lat: 60, height: 500, heading: 0, pitch: -45 }, root, 512, 512);
  near(c.eye[0], 0, 1e-6, 'east');
  near(c.eye[1], 0, 1e-6, 'north');
  near(c.eye[2], 500, 1e-6, 'up');
  assert.deepEqual(Array.from(transformPoint(Y_UP_TO_Z_UP, [1, 2, 3])), [1, -3, 2]);
});
