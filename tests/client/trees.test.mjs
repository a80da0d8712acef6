// Tree tiles (docs/tile-format.md "Trees") through the client reader: the tiler
// tiles tests/data/tiler/trees.osm, and every tree tile's instances, expanded by
// client/src/core/instancing.js, match what the C++ reader (merian-tiler inspect)
// expands: the same vertices, feature ids, edge records and shadow volume; every
// instance drawn, each a row (building "tree:<kind>").
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readdirSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { parseGlb, featureProperties } from '../../client/src/core/glb.js';
import { expandInstances } from '../../client/src/core/instancing.js';
import { dracoDecoder } from './helpers/glb_builder.mjs';
import { repoRoot, tilerBin } from '../support/paths.mjs';

const skip = existsSync(tilerBin) ? false : `no tiler at ${tilerBin}`;

function treeTiles(dir) {
  const root = path.join(dir, 'tiles', 'trees');
  const out = [];
  for (const x of readdirSync(root)) for (const y of readdirSync(path.join(root, x))) out.push(path.join(root, x, y));
  return out.sort();
}

test('tree tiles: instances expanded alike by the client and the C++ reader', { skip, timeout: 120_000 }, async (t) => {
  const dir = mkdtempSync(path.join(tmpdir(), 'merian-trees-'));
  t.after(() => rmSync(dir, { recursive: true, force: true }));
  const run = spawnSync(tilerBin, [path.join(repoRoot, 'tests/data/tiler/trees.osm'), '-q', '-o', path.join(dir, 'out')], { encoding: 'utf8' });
  assert.equal(run.status, 0, run.stderr);
  const report = JSON.parse(readFileSync(path.join(dir, 'out', 'report.json'), 'utf8'));
  const draco = await dracoDecoder();
  let drawn = 0;
  for (const f of treeTiles(path.join(dir, 'out'))) {
    const r = parseGlb(readFileSync(f), { draco, name: f, requireDraco: true });
    assert.ok(r.ok, r.error);
    assert.deepEqual(r.warnings, []);
    const c = r.value;
    assert.equal(c.propertyTable.class, 'building');
    const rows = c.propertyTable.count;
    assert.equal(c.featureCount, rows);
    assert.equal(new Set(c.featureIds).size, rows, `${f}: every instance drawn`);
    drawn += rows;
    const row = featureProperties(c, rows - 1);
    assert.ok(row.source_id && /^tree:(conifer|broadleaf|shrub)$/.test(row.building) && row.height > 0 && row.min_height === 0, JSON.stringify(row));
    // the C++ reader's expansion of the same file
    const cpp = spawnSync(tilerBin, ['inspect', f], { encoding: 'utf8', maxBuffer: 1 << 30 });
    assert.equal(cpp.status, 0, cpp.stderr);
    const d = JSON.parse(cpp.stdout);
    const positions = d.primitives.flatMap((p) => p.positions);
    const ids = d.primitives.flatMap((p) => p.feature_ids);
    assert.equal(c.vertexCount, ids.length, `${f}: vertices`);
    for (let i = 0; i < positions.length; i++) assert.ok(Math.abs(positions[i] - c.positions[i]) < 1e-3, `${f}: position ${i}`);
    assert.deepEqual(Array.from(c.featureIds), ids);
    assert.equal(c.nprEdges.count, d.primitives.reduce((n, p) => n + p.edge_info.length, 0), `${f}: edge records`);
    assert.ok(c.shadowVolume && c.shadowVolume.leftOut === 0, `${f}: shadow casters left out`);
    assert.equal(c.shadowVolume.indices.length, d.shadow_volume.indices.length, `${f}: shadow volume triangles`);
  }
  assert.equal(drawn, report.trees.drawn);
  assert.equal(drawn, report.trees.planted);
});

test('expandInstances: T · R · S per instance, normals by the inverse scale', () => {
  // one triangle, two instances: the second turned 90° about y, scaled (2, 3, 2), moved (10, 0, 0)
  const prim = { positions: Float32Array.from([1, 0, 0, 0, 1, 0, 0, 0, 1]), normals: Float32Array.from([1, 0, 0, 0, 1, 0, 0, 0, 1]),
    surfaces: Uint8Array.from([1, 2, 2]), indices: Uint32Array.from([0, 1, 2]), outline: Uint32Array.from([0, 1]) };
  const s = Math.SQRT1_2;
  const inst = { count: 2, translation: Float32Array.from([0, 0, 0, 10, 0, 0]), rotation: Float32Array.from([0, 0, 0, 1, 0, s, 0, s]),
    scale: Float32Array.from([1, 1, 1, 2, 3, 2]), featureIds: Float32Array.from([4, 7]) };
  const e = expandInstances(prim, inst);
  assert.equal(e.vertexCount, 6);
  assert.deepEqual(Array.from(e.featureIds), [4, 4, 4, 7, 7, 7]);
  assert.deepEqual(Array.from(e.indices), [0, 1, 2, 3, 4, 5]);
  assert.deepEqual(Array.from(e.outline), [0, 1, 3, 4]);
  assert.deepEqual(Array.from(e.surfaces), [1, 2, 2, 1, 2, 2]);
  const near = (a, b) => a.every((v, i) => Math.abs(v - b[i]) < 1e-6);
  // x → (2, 0, 0) turned +90° about y → (0, 0, -2), then + (10, 0, 0)
  assert.ok(near(Array.from(e.positions.subarray(9, 12)), [10, 0, -2]), String(e.positions.subarray(9, 12)));
  assert.ok(near(Array.from(e.positions.subarray(12, 15)), [10, 3, 0]));
  assert.ok(near(Array.from(e.normals.subarray(9, 12)), [0, 0, -1]));
  assert.ok(near(Array.from(e.normals.subarray(12, 15)), [0, 1, 0]));
});
