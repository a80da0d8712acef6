// Façade level of detail (client/src/core/facade_lod.js; docs/rendering.md "Façades"):
// along a camera path that approaches a street of buildings with a hand-held wobble,
// the windows a frame shows change little from frame to frame — the flicker metric of
// scripts/bench/lod_metrics.mjs over the buildings showing windows stays under a bound
// and each building switches level at most once per threshold — while the same path
// without the hysteresis band makes the buildings near a threshold shimmer.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { facadeLevel, facadeLevels, floorPixels, packFacadeLevels, eyeInMesh } from '../../client/src/core/facade_lod.js';
import { flicker } from '../../scripts/bench/lod_metrics.mjs';
import { deriveFacades } from '../../client/src/core/facades.js';
import { caseMesh } from './facade_cases.mjs';
import STYLE_SCHEMA from '../../client/src/style/style.schema.json' with { type: 'json' };

const D = STYLE_SCHEMA.properties.facades.properties;
const SETTINGS = { windowPx: D.window_px.default, bandPx: D.band_px.default, hysteresis: D.hysteresis.default };

// A street: 40 boxes 12 × 8 m, 9 m high, every 20 m along x (their boxes, floor height 3 m).
function street() {
  const one = deriveFacades(caseMesh({ size: [12, 8], eave: 9, levels: -1, doors: [] })).features;
  const n = 40;
  const features = new Float32Array(7 * n);
  for (let i = 0; i < n; i++) {
    features.set(one, 7 * i);
    features[7 * i] += 20 * i;
    features[7 * i + 3] += 20 * i;
  }
  return features;
}

// The camera flies along the street from 1,500 m down to 20 m in front of it, 2 m above
// ground, with a wobble of ±4 % of its distance at 1.7 cycles per 10 frames.
function path(frames = 400) {
  return Array.from({ length: frames }, (_, i) => {
    const t = i / (frames - 1);
    const dist = 1500 * (1 - t) + 20 * t;
    return [400, 2, -(dist * (1 + 0.04 * Math.sin(i * 1.07)))];
  });
}

function run(settings, focalPx = 700) {
  const features = street();
  let levels = null;
  const frames = [];
  for (const eye of path()) {
    levels = facadeLevels(features, eye, focalPx, settings, levels);
    frames.push(levels);
  }
  const windows = frames.map((l) => Uint8Array.from(l, (x) => (x === 2 ? 1 : 0)));
  const flips = windows.slice(1).map((w, i) => flicker(windows[i], w));
  const switches = new Uint32Array(features.length / 7);
  for (let i = 1; i < frames.length; i++) for (let f = 0; f < switches.length; f++) if (frames[i][f] !== frames[i - 1][f]) switches[f] += 1;
  return { mean: flips.reduce((a, x) => a + x, 0) / flips.length, maxSwitches: Math.max(...switches), last: frames.at(-1), first: frames[0] };
}

test('along a wobbling approach the windows do not shimmer (flicker bound), each building switches once per threshold', (t) => {
  const h = run(SETTINGS);
  assert.ok(h.first.every((l) => l === 0), 'from 1,500 m every façade is plain');
  assert.ok(h.last.some((l) => l === 2), 'at 20 m the nearest show windows');
  assert.ok(h.maxSwitches <= 2, `at most 2 level changes per building (plain → bands → windows), got ${h.maxSwitches}`);
  assert.ok(h.mean <= 0.01, `mean window flicker ${h.mean.toFixed(4)} ≤ 0.01`);
  const none = run({ ...SETTINGS, hysteresis: 0 });
  t.diagnostic(`window flicker per frame: ${h.mean.toFixed(4)} with hysteresis ${SETTINGS.hysteresis} (at most ${h.maxSwitches} level changes per building), ${none.mean.toFixed(4)} without (${none.maxSwitches})`);
  assert.ok(none.maxSwitches > 2, `without hysteresis the wobble makes levels chatter (${none.maxSwitches} changes)`);
  assert.ok(none.mean > h.mean, `without hysteresis more flicker (${none.mean.toFixed(4)} > ${h.mean.toFixed(4)})`);
});

test('without history the thresholds decide; with it, the band holds the level', () => {
  const s = { windowPx: 10, bandPx: 4, hysteresis: 0.2 };
  assert.equal(facadeLevel(10, s), 2);
  assert.equal(facadeLevel(9.9, s), 1);
  assert.equal(facadeLevel(3.9, s), 0);
  assert.equal(facadeLevel(9, s, 1), 1, 'below 12 px a bands building stays at bands');
  assert.equal(facadeLevel(12.1, s, 1), 2);
  assert.equal(facadeLevel(8.1, s, 2), 2, 'above 8 px a windows building keeps its windows');
  assert.equal(facadeLevel(7.9, s, 2), 1);
  assert.equal(facadeLevel(3.3, s, 1), 1);
  assert.equal(facadeLevel(3.1, s, 1), 0);
});

test('floor pixels: floor height × focal / distance to the nearest point of the box', () => {
  const f = Float32Array.from([0, 0, 0, 10, 10, 10, 3]);
  assert.ok(Math.abs(floorPixels(f, [5, 5, -100], 700)[0] - 21) < 1e-9);
  assert.ok(Math.abs(floorPixels(f, [5, 5, 5], 700)[0] - 2100) < 1e-9, 'inside: 1 m');
});

test('levels pack 8 to a float, 2 bits each, and the eye goes into the mesh frame', () => {
  const levels = Uint8Array.from([2, 1, 0, 2, 0, 0, 0, 1, 2]);
  const p = packFacadeLevels(levels);
  assert.equal(p.length, 256);
  assert.equal(p[0], 2 + 1 * 4 + 2 * 64 + 1 * 4 ** 7);
  assert.equal(p[1], 2);
  // y-up → z-up model with a translation: the root-frame eye (1, 2, 3) + t
  const model = [1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 10, 20, 30, 1];
  const e = eyeInMesh(model, [11, 22, 33]);
  assert.deepEqual(e.map((x) => Math.round(x * 1e9) / 1e9), [1, 3, -2]);
});

// The cases server/src/render/facade_lod.cpp runs too (tests/server/render_facade_lod.test.cpp).
test('shared level-of-detail cases (tests/data/facades/lod_cases.json)', async () => {
  const { readFileSync } = await import('node:fs');
  const c = JSON.parse(readFileSync(new URL('../data/facades/lod_cases.json', import.meta.url)));
  const s = { windowPx: c.settings.window_px, bandPx: c.settings.band_px, hysteresis: c.settings.hysteresis };
  for (const k of c.levels) assert.equal(facadeLevel(k.px, s, k.previous), k.level, JSON.stringify(k));
  const b = c.buildings;
  const levels = facadeLevels(Float32Array.from(b.features.flat()), b.eye, b.focal_px, s, null);
  assert.deepEqual(Array.from(levels), b.levels);
  const packed = packFacadeLevels(levels);
  assert.equal(packed[0], b.packed);
  assert.ok(packed.subarray(1).every((x) => x === 0));
});
