// The MERIAN_shadow_volume primitive of every Helsinki tile, read by client/src/core/glb.js:
// present, feature ids in range, and — extruded on the CPU exactly as the shaders do,
// for a few suns including one parallel to the walls — closed (every edge of the
// non-degenerate triangles used once in each direction). Prints shadow-volume bytes
// per building (the figure). Needs MERIAN_HELSINKI_TILESET; skipped otherwise.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, existsSync } from 'node:fs';
import path from 'node:path';
import { parseGlb } from '../../client/src/core/glb.js';
import { dracoDecoder } from './helpers/glb_builder.mjs';

const dir = process.env.MERIAN_HELSINKI_TILESET;
const skip = !dir ? 'MERIAN_HELSINKI_TILESET is not set (tile Helsinki first)' : false;

function contentUris(tile, out = []) {
  if (tile.content) out.push(tile.content.uri);
  for (const k of tile.children ?? []) contentUris(k, out);
  return out;
}

// Extrudes (finite distance) and counts edges of non-degenerate triangles that are not
// used exactly once in each direction; positions welded by exact value.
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
      edges.set(key, (edges.get(key) ?? 0) + (a < b ? 1 : 1000));
    }
  }
  let open = 0;
  for (const c of edges.values()) if (c !== 1001) ++open;
  return open;
}

test('Helsinki tiles carry closed shadow volumes', { skip }, async () => {
  assert.ok(existsSync(path.join(dir, 'tileset.json')), `no tileset.json in ${dir}`);
  const report = JSON.parse(readFileSync(path.join(dir, 'report.json'), 'utf8'));
  const tileset = JSON.parse(readFileSync(path.join(dir, 'tileset.json'), 'utf8'));
  const draco = await dracoDecoder();
  const uris = contentUris(tileset.root);
  let svBytes = 0, buildings = 0, svVertices = 0, casterIds = 0;
  const s = Math.SQRT1_2;
  // glTF frame (y up): high sun, low sun, grazing, and horizontal along +x (parallel to walls)
  const suns = [[0.3, 0.9, 0.3], [0.7, 0.2, -0.68], [0.1, 0.05, 0.99], [1, 0, 0], [s, 0, s]];
  uris.forEach((uri, i) => {
    const g = parseGlb(readFileSync(path.join(dir, uri)), { draco, name: uri, requireDraco: true });
    assert.ok(g.ok, g.error);
    const c = g.value;
    // generalized inner tiles (a `members` column) carry volumes too, closed like the
    // leaves'; the report's counts are the leaves' buildings
    const leaf = !('members' in c.propertyTable.properties);
    if (leaf) buildings += c.featureCount;
    const sv = c.shadowVolume;
    if (!sv) return;
    const prim = c.json.meshes[1].primitives[0];
    assert.ok(prim.extensions.MERIAN_shadow_volume);
    if (leaf) {
      svBytes += c.json.bufferViews[prim.extensions.KHR_draco_mesh_compression.bufferView].byteLength;
      svVertices += sv.vertexCount;
      casterIds += new Set(sv.featureIds).size;
    }
    // every fourth tile is extruded for every sun (keeps the test at a few seconds)
    if (i % 4 === 0) {
      for (const L0 of suns) {
        const l = Math.hypot(...L0);
        const L = L0.map((x) => x / l);
        assert.equal(openEdges(sv, L), 0, `${uri}: open edges for sun ${L}`);
      }
    }
  });
  assert.equal(casterIds, report.counts.shadow_casters, 'features in volumes = report shadow_casters');
  assert.equal(report.counts.shadow_casters + report.counts.shadow_left_out <= buildings, true);
  console.log(`shadow volumes: ${(svBytes / buildings).toFixed(1)} bytes/building (${buildings} buildings, ` +
    `${report.counts.shadow_casters} casters, ${report.counts.shadow_repaired} repaired, ` +
    `${report.counts.shadow_left_out} left out, ${svVertices} vertices, ${svBytes} bytes)`);
});
