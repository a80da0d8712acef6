// client/src/core/ground.js: the tileset's ground (extras.merian_ground) read as
// tiler/src/model/ground.cpp computes it, broken extras refused by name, and a
// camera below the terrain lifted above it while the plane leaves cameras alone.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { groundOf, keepAboveGround, PLANE } from '../../client/src/core/ground.js';
import { MIN_EYE_HEIGHT, zoom } from '../../client/src/core/controls.js';

// the saddle of tests/tiler/stage_ground.test.cpp: one cell, h = 10 (u + v - 2uv)
const saddle = { extras: { merian_ground: { x0: -5, y0: 3, spacing: 10, nx: 2, ny: 2, heights: [0, 10, 10, 0] } } };

test('without extras the ground is the plane', () => {
  const g = groundOf({ asset: { version: '1.1' } });
  assert.ok(g.ok);
  assert.equal(g.value, PLANE);
  assert.equal(g.value.heightAt(123, -4), 0);
});

test('bilinear between nodes, continued at the border', () => {
  const g = groundOf(saddle).value;
  assert.equal(g.flat, false);
  assert.equal(g.heightAt(-5, 3), 0);
  assert.equal(g.heightAt(5, 3), 10);
  assert.equal(g.heightAt(0, 8), 5);
  assert.equal(g.heightAt(0, -100), 5);   // below the grid: the lower border's middle
  assert.equal(g.heightAt(500, 13), 0);   // beyond the corner node (1, 1)
  assert.ok(Math.abs(g.heightAt(-2, 5) - 10 * (0.3 + 0.2 - 2 * 0.3 * 0.2)) < 1e-12);
});

test('broken extras are refused, naming the member', () => {
  const broken = (patch) => groundOf({ extras: { merian_ground: { ...saddle.extras.merian_ground, ...patch } } });
  assert.match(broken({ spacing: 0 }).error, /spacing/);
  assert.match(broken({ nx: 1.5 }).error, /nx and ny/);
  assert.match(broken({ heights: [1, 2, 3] }).error, /nx × ny = 4/);
  assert.match(broken({ heights: [1, 2, 'x', 4] }).error, /heights must be numbers/);
  assert.match(broken({ x0: null }).error, /x0/);
});

test('a camera below the terrain is lifted above it; the plane keeps it', () => {
  const g = groundOf(saddle).value;
  const below = { eye: [5, 3, 4], heading: 30, pitch: -20, fov: 45 };
  const lifted = keepAboveGround(below, g);
  assert.deepEqual(lifted.eye, [5, 3, 10 + MIN_EYE_HEIGHT]);
  assert.equal(lifted.heading, 30);
  assert.equal(lifted.pitch, -20);
  const above = { ...below, eye: [5, 3, 50] };
  assert.equal(keepAboveGround(above, g), above);
  assert.equal(keepAboveGround(below, PLANE), below);
});

test('zooming in over a hill stops above the hill, not the plane z = 0', () => {
  const hill = groundOf({ extras: { merian_ground: { x0: -1000, y0: -1000, spacing: 2000, nx: 2, ny: 2, heights: [200, 200, 200, 200] } } }).value;
  let cam = { eye: [0, -300, 600], heading: 0, pitch: -45, fov: 45 };
  for (let i = 0; i < 40; i++) cam = keepAboveGround(zoom(cam, 400, 300, { width: 800, height: 600 }, 0.5, hill.heightAt(cam.eye[0], cam.eye[1])), hill);
  assert.ok(cam.eye[2] >= 200 + MIN_EYE_HEIGHT - 1e-9, `eye at ${cam.eye[2]}`);
});
