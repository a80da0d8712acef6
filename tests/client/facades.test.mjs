// Façade parameters (client/src/core/facades.js; docs/tile-format.md "Façades") on the
// shared cases of tests/data/facades/window_cases.json, which the C++ reader runs too
// (tests/tiler/facades.test.cpp): floors from levels or the wall height, bays from the
// wall length, doors, windows per wall; the per-vertex coordinates along each wall; and
// on the tiled Helsinki extract, floors that follow the rows' levels.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { FACADE_RULE, deriveFacades, wallWindows } from '../../client/src/core/facades.js';
import { caseMesh } from './facade_cases.mjs';

const cases = JSON.parse(readFileSync(new URL('../data/facades/window_cases.json', import.meta.url)));

test('the rule constants are the case file\'s', () => {
  assert.deepEqual({ storey: FACADE_RULE.storey, bay: FACADE_RULE.bay, min_bay: FACADE_RULE.minBay, min_height: FACADE_RULE.minHeight }, cases.rule);
});

for (const c of cases.cases) {
  test(`window cases: ${c.name}`, () => {
    const m = caseMesh(c);
    const f = deriveFacades(m);
    assert.equal(f.walls.length, c.walls.length, 'walls');
    c.walls.forEach((w, i) => {
      const got = f.walls[i];
      assert.ok(Math.abs(got.length - w.length) < 1e-4, `wall ${i} length ${got.length}`);
      assert.equal(got.bays, w.bays, `wall ${i} bays`);
      assert.equal(got.floors, c.floors, `wall ${i} floors`);
      assert.equal(got.door, !!w.door, `wall ${i} door`);
    });
    assert.equal(f.walls.reduce((a, w) => a + wallWindows(w), 0), c.windows, 'windows');
    // along-wall coordinates run from 0 to the wall's length; heights from the base
    const n = m.positions.length / 3;
    for (let v = 0; v < n; v++) {
      if (m.surfaces[v] !== 1) { assert.equal(f.vertex[8 * v + 4], 0, 'no floors off walls'); continue; }
      const u = f.vertex[8 * v], len = f.vertex[8 * v + 6];
      assert.ok(u >= -1e-5 && u <= len + 1e-5, `u ${u} in [0, ${len}]`);
      assert.ok(Math.abs(f.vertex[8 * v + 1] - m.positions[3 * v + 1]) < 1e-5, 'height above the base');
    }
    assert.ok(f.features[6] >= 0 && (c.floors === 0 || Math.abs(f.features[6] * c.floors - c.eave) < 1e-4), 'floor height × floors = eave');
  });
}

// On the tiled Helsinki extract: every leaf's walls get façades from what the tile
// already holds (no attribute or extension of their own: 0 bytes per building), and the
// floors follow the rows' levels wherever building:levels is given.
const dir = process.env.MERIAN_HELSINKI_TILESET;
test('Helsinki: façades derived from the tiles as they are, floors from levels', { skip: !dir && 'MERIAN_HELSINKI_TILESET is not set' }, async () => {
  const { parseGlb } = await import('../../client/src/core/glb.js');
  const { dracoDecoder } = await import('./helpers/glb_builder.mjs');
  const path = (await import('node:path')).default;
  const draco = await dracoDecoder();
  const tileset = JSON.parse(readFileSync(path.join(dir, 'tileset.json'), 'utf8'));
  const leaves = [];
  (function walk(t) {
    if (t.content && !(t.children ?? []).length && /^tiles\/\d/.test(t.content.uri)) leaves.push(t.content.uri);
    for (const k of t.children ?? []) walk(k);
  })(tileset.root);
  assert.ok(leaves.length > 0, 'leaf tiles');
  let buildings = 0, withWalls = 0, withLevels = 0, levelsMatch = 0, windows = 0, low = 0;
  for (const uri of leaves) {
    const g = parseGlb(readFileSync(path.join(dir, uri)), { draco, name: uri, requireDraco: true });
    assert.ok(g.ok, g.error);
    const p = g.value;
    const attrs = Object.keys(p.json.meshes[0].primitives[0].attributes).sort();
    assert.deepEqual(attrs, ['NORMAL', 'POSITION', '_FEATURE_ID_0', '_FEATURE_ID_1'], `${uri}: no façade attribute in the tile`);
    assert.ok(!JSON.stringify(p.json.extensionsUsed ?? []).toLowerCase().includes('facade'), `${uri}: no façade extension`);
    const levels = p.propertyTable.properties.levels;
    const floorsOf = new Map();
    for (const w of p.facades.walls) {
      floorsOf.set(w.feature, w.floors);
      windows += wallWindows(w);
    }
    const drawn = new Set(p.featureIds);
    for (const f of drawn) {
      buildings += 1;
      if (floorsOf.has(f)) withWalls += 1;
      // walls lower than 2 m (parts on a roof, a one-level gabled hut) have no floor
      if (levels[f] > 0 && floorsOf.get(f) > 0) {
        withLevels += 1;
        if (floorsOf.get(f) === levels[f]) levelsMatch += 1;
      }
      if (floorsOf.get(f) === 0) low += 1;
    }
  }
  assert.ok(withWalls / buildings > 0.95, `${withWalls} of ${buildings} drawn buildings have wall faces`);
  assert.ok(withLevels > 0, 'some buildings are tagged building:levels');
  assert.equal(levelsMatch, withLevels, 'floors = building:levels wherever it is given and the walls are at least 2 m high');
  assert.ok(low / buildings < 0.05, `${low} of ${buildings} buildings with walls below 2 m (no floor)`);
  assert.ok(windows > buildings, `${windows} windows on ${buildings} buildings`);
});
