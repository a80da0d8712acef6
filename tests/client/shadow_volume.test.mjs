// The shadow volume of every Helsinki tile, derived by client/src/core/glb.js
// (shadow_volume.js) from the decoded primitive that carries MERIAN_shadow_volume:
// the casters and repairs the tiler counted, at most its quads; feature ids in range; extruded on the
// CPU exactly as the shaders do, for a few suns including one parallel to the walls,
// closed (every edge of the non-degenerate triangles used once in each direction); and on
// some tiles equal, value for value, to the volume the C++ reader derives (`merian-tiler
// inspect`), so the browser and OSMesa draw one volume. Needs MERIAN_HELSINKI_TILESET;
// skipped otherwise.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, existsSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import { parseGlb } from '../../client/src/core/glb.js';
import { dracoDecoder } from './helpers/glb_builder.mjs';
import { tilerBin } from '../support/paths.mjs';

const dir = process.env.MERIAN_HELSINKI_TILESET;
const skip = !dir ? 'MERIAN_HELSINKI_TILESET is not set (tile Helsinki first)' : false;

function contentUris(tile, out = []) {
  if (tile.content) out.push(tile.content.uri);
  for (const k of tile.children ?? []) contentUris(k, out);
  return out;
}

// Extrudes (finite distance) and counts edges of non-degenerate triangles not used as
// often in one direction as in the other (a closed, consistently oriented surface, which
// is what z-fail stencil counting needs); positions welded by exact value. Once each way
// is not required: where the silhouette passes one vertex twice (faces around it lit,
// unlit, lit, unlit at a grazing sun) two side quads share the extruded edge.
export function openEdges(sv, L, D = 1000) {
  const n = sv.vertexCount;
  const p = Float64Array.from(sv.positions);
  for (let v = 0; v < n; v++) {
    const d = sv.normals[3 * v] * L[0] + sv.normals[3 * v + 1] * L[1] + sv.normals[3 * v + 2] * L[2];
    if (d < 0) for (let k = 0; k < 3; k++) p[3 * v + k] -= L[k] * D;
  }
  const ids = new Map();
  const weld = new Uint32Array(n);
  for (let v = 0; v < n; v++) {
    const key = `${sv.featureIds[v]}|${p[3 * v]}|${p[3 * v + 1]}|${p[3 * v + 2]}`;
    if (!ids.has(key)) ids.set(key, ids.size);
    weld[v] = ids.get(key);
  }
  const edges = new Map();
  for (let t = 0; t < sv.indices.length; t += 3) {
    const w = [weld[sv.indices[t]], weld[sv.indices[t + 1]], weld[sv.indices[t + 2]]];
    if (w[0] === w[1] || w[1] === w[2] || w[0] === w[2]) continue;
    for (let k = 0; k < 3; k++) {
      const a = w[k], b = w[(k + 1) % 3];
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      edges.set(key, (edges.get(key) ?? 0) + (a < b ? 1 : -1));
    }
  }
  let open = 0;
  for (const c of edges.values()) if (c !== 0) ++open;
  return open;
}

test('Helsinki tiles carry closed shadow volumes', { skip }, async () => {
  assert.ok(existsSync(path.join(dir, 'tileset.json')), `no tileset.json in ${dir}`);
  const report = JSON.parse(readFileSync(path.join(dir, 'report.json'), 'utf8'));
  const tileset = JSON.parse(readFileSync(path.join(dir, 'tileset.json'), 'utf8'));
  const draco = await dracoDecoder();
  const uris = contentUris(tileset.root);
  let buildings = 0, svVertices = 0, casterIds = 0, compared = 0;
  const sum = { casters: 0, repaired: 0, leftOut: 0, quads: 0 };
  const s = Math.SQRT1_2;
  // glTF frame (y up): high sun, low sun, grazing, and horizontal along +x (parallel to walls)
  const suns = [[0.3, 0.9, 0.3], [0.7, 0.2, -0.68], [0.1, 0.05, 0.99], [1, 0, 0], [s, 0, s]];
  uris.forEach((uri, i) => {
    const g = parseGlb(readFileSync(path.join(dir, uri)), { draco, name: uri, requireDraco: true });
    assert.ok(g.ok, g.error);
    const c = g.value;
    // generalized inner tiles (a `members` column) carry volumes too, closed like the
    // leaves'; the report's counts are the leaves' buildings
    // tree tiles (docs/tile-format.md "Trees"): one volume over every instance of their
    // prototypes (one mesh each); their trees are no buildings of the report's counts
    const trees = uri.startsWith('tiles/trees/');
    const leaf = !trees && !('members' in c.propertyTable.properties);
    if (leaf) buildings += c.propertyTable.count;
    assert.equal(c.json.meshes.length, trees ? c.json.nodes.length : 1, `${uri}: the volume has no mesh of its own`);
    const sv = c.shadowVolume;
    if (!sv) return;
    assert.deepEqual(c.json.meshes[0].primitives[0].extensions.MERIAN_shadow_volume, { version: 2 });
    if (leaf) {
      for (const k of Object.keys(sum)) sum[k] += sv[k];
      svVertices += sv.vertexCount;
      casterIds += new Set(sv.featureIds).size;
    }
    for (const f of sv.featureIds) assert.ok(f >= 0 && f < c.propertyTable.count && Number.isInteger(f), `${uri}: feature id ${f}`);
    // every fourth tile is extruded for every sun (keeps the test at a few seconds)
    if (i % 4 === 0) {
      for (const L0 of suns) {
        const l = Math.hypot(...L0);
        const L = L0.map((x) => x / l);
        assert.equal(openEdges(sv, L), 0, `${uri}: open edges for sun ${L}`);
      }
    }
    // every third tile against the C++ reader's volume
    if (i % 3 === 0) {
      const r = spawnSync(tilerBin, ['inspect', path.join(dir, uri)], { encoding: 'utf8', maxBuffer: 1 << 30 });
      assert.equal(r.status, 0, r.stderr);
      const cpp = JSON.parse(r.stdout).shadow_volume;
      for (const [js, key] of [[sv.positions, 'positions'], [sv.normals, 'normals'], [sv.featureIds, 'feature_ids'], [sv.indices, 'indices']]) {
        assert.equal(js.length, cpp[key].length, `${uri}: shadow volume ${key} length, JS vs C++`);
        const bad = js.findIndex((v, k) => v !== cpp[key][k]);
        assert.equal(bad, -1, `${uri}: shadow volume ${key}[${bad}] JS ${js[bad]} vs C++ ${cpp[key][bad]}`);
      }
      ++compared;
    }
  });
  assert.ok(compared > 0);
  // derived from the decoded tiles, the volume has the casters the tiler counted; quads
  // only where the faces' decoded normals differ (two faces whose normals Draco quantises
  // to one extrude alike, so their quad could never open), so at most the tiler's
  assert.equal(casterIds, sum.casters);
  assert.deepEqual([sum.casters, sum.repaired, sum.leftOut],
    [report.counts.shadow_casters, report.counts.shadow_repaired, report.counts.shadow_left_out],
    'casters, repaired, left out: derived from the decoded tiles = the tiler\'s counts');
  assert.ok(sum.quads <= report.counts.shadow_quads && sum.quads >= 0.9 * report.counts.shadow_quads,
    `quads ${sum.quads} against the tiler's ${report.counts.shadow_quads}`);
  console.log(`shadow volumes: 0 bytes/building, derived (${buildings} buildings, ${sum.casters} casters, ` +
    `${sum.repaired} repaired, ${sum.leftOut} left out, ${sum.quads} quads, ${svVertices} vertices; ` +
    `${compared} tiles equal to the C++ reader's)`);
});
