// client/src/core/fade.js: visibilities over time, complementary fades for a level
// change, leaving tiles dropped once invisible or unloaded.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Fader } from '../../client/src/core/fade.js';

// The pixels a fade keeps, with the shaders' rule (shaders/gbuffer.frag faded_out).
const BAYER = [0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5];
const kept = (fade) => BAYER.map((b) => (b + 0.5) / 16).map((t) => (fade >= 0 ? t < fade : t >= 1 + fade));

test('a tile fades in over the duration and then stays at 1', () => {
  const f = new Fader({ durationMs: 100 });
  assert.deepEqual(f.update(['a'], 0), [{ tile: 'a', fade: 0 }]);
  assert.equal(f.active, true);
  assert.deepEqual(f.update(['a'], 25), [{ tile: 'a', fade: 0.25 }]);
  assert.deepEqual(f.update(['a'], 125), [{ tile: 'a', fade: 1 }]);
  assert.equal(f.active, false);
  assert.deepEqual(f.update(['a'], 500), [{ tile: 'a', fade: 1 }]);
});

test('a level change cross-fades: parent and children cover complementary pixels', () => {
  const f = new Fader({ durationMs: 100 });
  f.update(['parent'], 0);
  f.update(['parent'], 200);
  for (const t of [230, 260, 290]) {
    const out = f.update(['c0', 'c1'], t);
    const fade = Object.fromEntries(out.map((o) => [o.tile, o.fade]));
    assert.ok(fade.parent < 0 && fade.c0 > 0, JSON.stringify(out));
    const child = kept(fade.c0), parent = kept(fade.parent);
    // every pixel drawn by exactly one of the two levels
    for (let i = 0; i < 16; i++) assert.notEqual(child[i], parent[i], `pixel ${i} at ${t} ms`);
  }
  const done = f.update(['c0', 'c1'], 400);
  assert.deepEqual(done, [{ tile: 'c0', fade: 1 }, { tile: 'c1', fade: 1 }]);
  assert.equal(f.active, false);
});

test('a leaving tile whose content is gone is dropped at once', () => {
  const f = new Fader({ durationMs: 100 });
  f.update(['a'], 0);
  f.update(['a'], 100);
  assert.deepEqual(f.update([], 110, (t) => t !== 'a'), []);
  assert.equal(f.active, false);
});

test('duration 0 switches at once', () => {
  const f = new Fader({ durationMs: 0 });
  assert.deepEqual(f.update(['a'], 0), [{ tile: 'a', fade: 1 }]);
  assert.deepEqual(f.update(['b'], 1), [{ tile: 'b', fade: 1 }]);
  assert.equal(f.active, false);
});
