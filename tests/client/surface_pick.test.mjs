// client/src/core/surface_pick.js: the surface (ground, wall, roof) a picking ray meets
// first, on the surface-tagged box fixture (tests/client/fixtures/glb/good-surfaces.glb).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseGlb } from '../../client/src/core/glb.js';
import { Y_UP_TO_Z_UP } from '../../client/src/core/mat4.js';
import { pixelRay, surfaceAlongRay } from '../../client/src/core/surface_pick.js';
import { dracoDecoder } from './helpers/glb_builder.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const draco = await dracoDecoder();
const content = parseGlb(readFileSync(path.join(here, 'fixtures/glb/good-surfaces.glb')), { draco }).value;
// Root frame = the tile frame, z up (as a tile at the root's origin).
const M = Y_UP_TO_Z_UP;

test('a ray from above meets the roof, from the side a wall, from below the ground', () => {
  // box 0: x 0..10 east, y 0..8 north, 0..12 m high
  assert.equal(surfaceAlongRay(content, M, 0, { origin: [5, 4, 100], direction: [0, 0, -1] }), 'roof');
  assert.equal(surfaceAlongRay(content, M, 0, { origin: [-50, 4, 6], direction: [1, 0, 0] }), 'wall');
  assert.equal(surfaceAlongRay(content, M, 0, { origin: [5, 4, -20], direction: [0, 0, 1] }), 'ground');
  // oblique, from above the south-west: enters through the roof
  assert.equal(surfaceAlongRay(content, M, 0, { origin: [3, 2, 40], direction: [0.1, 0.1, -1] }), 'roof');
});

test('only the picked feature counts, and a miss is null', () => {
  // box 1 (x 20..26, y 5..11, 30 m) stands in the ray's way only for feature 1
  const ray = { origin: [23, 8, 100], direction: [0, 0, -1] };
  assert.equal(surfaceAlongRay(content, M, 1, ray), 'roof');
  assert.equal(surfaceAlongRay(content, M, 0, ray), null);
  assert.equal(surfaceAlongRay({ ...content, surfaces: null }, M, 1, ray), null);
});

test('pixelRay: the centre pixel looks along forward, corners spread by the fov', () => {
  const frame = { eye: [1, 2, 3], forward: [0, 1, 0], right: [1, 0, 0], up: [0, 0, 1], fov: 90, width: 200, height: 100 };
  const c = pixelRay(frame, 100, 50, 200, 100);
  assert.deepEqual(c.origin, [1, 2, 3]);
  assert.deepEqual(c.direction.map((v) => Math.round(v * 1e9) / 1e9), [0, 1, 0]);
  const tl = pixelRay(frame, 0, 0, 200, 100).direction; // tan(45°) = 1, aspect 2
  assert.ok(Math.abs(tl[0] + 2) < 1e-9 && Math.abs(tl[1] - 1) < 1e-9 && Math.abs(tl[2] - 1) < 1e-9);
});
