// Façade parameters (client/src/core/facades.js; docs/tile-format.md "Façades") on the
// shared cases of tests/data/facades/window_cases.json, which the C++ reader runs too
// (tests/tiler/facades.test.cpp): floors from levels or the wall height, bays from the
// wall length, doors, windows per wall; the per-vertex coordinates along each wall; and
// on the tiled Helsinki extract, floors that follow the rows' levels.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { FACADE_RULE, deriveFacades, entranceMetres, wallWindows } from '../../client/src/core/facades.js';
import { caseMesh } from './facade_cases.mjs';

const cases = JSON.parse(readFileSync(new URL('../data/facades/window_cases.json', import.meta.url)));
const entranceCases = JSON.parse(readFileSync(new URL('../data/facades/entrance_cases.json', import.meta.url)));

// The entrances column of one row (shared with tests/tiler/facades.test.cpp).
for (const c of entranceCases.cases) {
  test(`entrance cases: ${c.name}`, () => assert.deepEqual(entranceMetres(c.row), c.metres));
}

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

// The one façade column the tiles store: entrances (docs/tile-format.md "Façades").
// tests/data/tiler/entrances.osm: way 101 has an entrance in the middle of its south
// wall and one tagged entrance=no; way 102 none; a loose entrance node belongs to no one.
test('entrances: the tiler writes the outline\'s entrance nodes, the reader puts a door on the nearest wall', async (t) => {
  const { spawnSync } = await import('node:child_process');
  const { mkdtempSync, readdirSync, rmSync } = await import('node:fs');
  const os = (await import('node:os')).default;
  const path = (await import('node:path')).default;
  const { tilerBin } = await import('../support/paths.mjs');
  const { parseGlb } = await import('../../client/src/core/glb.js');
  const { dracoDecoder } = await import('./helpers/glb_builder.mjs');
  const out = mkdtempSync(path.join(os.tmpdir(), 'merian-entrances-'));
  t.after(() => rmSync(out, { recursive: true, force: true }));
  const input = new URL('../data/tiler/entrances.osm', import.meta.url).pathname;
  const r = spawnSync(tilerBin, [input, '-o', path.join(out, 'ts'), '--no-ground'], { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  const leaves = readdirSync(path.join(out, 'ts', 'tiles'), { recursive: true }).filter((f) => f.endsWith('.glb'));
  const draco = await dracoDecoder();
  const rows = new Map();
  let def = null;
  for (const f of leaves) {
    const g = parseGlb(readFileSync(path.join(out, 'ts', 'tiles', f)), { draco, name: f, requireDraco: true });
    assert.ok(g.ok, g.error);
    const P = g.value.propertyTable.properties;
    def ??= g.value.json.extensions.EXT_structural_metadata.schema.classes.building.properties.entrances;
    P.source_id.forEach((id, k) => rows.set(id, { entrances: P.entrances?.[k] ?? [], walls: g.value.facades.walls.filter((w) => w.feature === k), levels: P.levels[k] }));
  }
  const a = rows.get('way/101'), b = rows.get('way/102');
  assert.ok(a && b, 'both buildings written');
  // the column as stored: VEC2 INT16 decimetres, a variable-length array per row
  assert.deepEqual(def, { type: 'VEC2', componentType: 'INT16', array: true, noData: [], default: [] });
  assert.equal(entranceMetres(a.entrances).length, 2, `one entrance on way/101 (entrance=no is none): ${JSON.stringify(a.entrances)}`);
  assert.deepEqual(b.entrances, [], 'way/102 has none');
  assert.equal(a.walls.filter((w) => w.door).length, 1, 'one door');
  const doorWall = a.walls.find((w) => w.door);
  assert.ok(Math.abs(doorWall.length - 20) < 0.2, `the door is on the 20 m south wall (${doorWall.length.toFixed(2)} m)`);
  assert.equal(a.walls.reduce((s, w) => s + wallWindows(w), 0), 3 * a.walls.reduce((s, w) => s + w.bays, 0) - 1, 'the door takes one window');
});
