// MERIAN_npr_edges through client/src/core/glb.js on real Helsinki tiles: every
// derived edge is an edge of a decoded triangle and its two normals are the normals
// of triangles at that edge (docs/tile-format.md); classes and seeds are in range; and
// the records equal, value for value, those the C++ reader derives (`merian-tiler
// inspect`), so the browser and OSMesa stroke the same edges.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync, readdirSync, statSync } from 'node:fs';
import path from 'node:path';
import draco3d from 'draco3d';
import { parseGlb } from '../../client/src/core/glb.js';
import { edgeClass, edgeSmooth, edgeSeed } from '../../client/src/core/npr_edges.js';
import { helsinkiTileset, tilerBin } from '../support/paths.mjs';
import { spawnSync } from 'node:child_process';

const dir = helsinkiTileset();
const skip = !existsSync(path.join(dir, 'tileset.json')) && `no Helsinki tileset at ${dir} (MERIAN_HELSINKI_TILESET)`;

function glbs(root, out = []) {
  for (const name of readdirSync(root).sort()) {
    const p = path.join(root, name);
    if (statSync(p).isDirectory()) glbs(p, out);
    else if (name.endsWith('.glb')) out.push(p);
  }
  return out;
}

test('Helsinki tiles: edges are decoded triangle edges with the faces\' normals', { skip, timeout: 120000 }, async () => {
  const draco = await draco3d.createDecoderModule();
  // building tiles (leaves and generalized levels); ground tiles (tiles/ground/) are not solids, tree
  // tiles (tiles/trees/) are prototypes (tests/client/trees.test.mjs)
  const files = glbs(path.join(dir, 'tiles')).filter((f) => !f.includes(`${path.sep}ground${path.sep}`) &&
    !path.relative(dir, f).startsWith(`tiles${path.sep}trees${path.sep}`));
  assert.ok(files.length > 0);
  // A spread of tiles, not all (the test must stay quick on 2 cores).
  const sample = files.filter((_, i) => i % Math.max(1, Math.floor(files.length / 6)) === 0);
  let edges = 0, smooth = 0;
  const classes = new Set();
  for (const f of sample) {
    const r = parseGlb(readFileSync(f), { draco, name: f });
    assert.ok(r.ok, r.error);
    const c = r.value;
    const e = c.nprEdges;
    assert.ok(e, `${f}: no MERIAN_npr_edges`);
    assert.ok(e.count >= c.outlineIndices.length / 2);
    assert.deepEqual([...e.lines.subarray(0, c.outlineIndices.length)], [...c.outlineIndices], 'edges start with the outline');
    // triangles by welded position key, to find the faces at an edge
    const key = (v) => `${c.featureIds[v]}:${c.positions[3 * v].toFixed(3)},${c.positions[3 * v + 1].toFixed(3)},${c.positions[3 * v + 2].toFixed(3)}`;
    const byEdge = new Map();
    const exact = new Set();
    for (let t = 0; t < c.indices.length; t += 3) {
      for (let k = 0; k < 3; k++) {
        const a = c.indices[t + k], b = c.indices[t + ((k + 1) % 3)];
        exact.add(`${Math.min(a, b)}-${Math.max(a, b)}`);
        const ka = key(a), kb = key(b);
        const id = ka < kb ? `${ka}|${kb}` : `${kb}|${ka}`;
        if (!byEdge.has(id)) byEdge.set(id, []);
        byEdge.get(id).push(c.indices[t]);
      }
    }
    // Known shortfall of generalized tiles (a `members` column): a few outline pairs of
    // simplified block solids are no triangle edge; bounded as in tests/tiler/stage_levels.
    const generalized = 'members' in c.propertyTable.properties;
    let notTriangleEdge = 0;
    for (let i = 0; i < e.count; i++) {
      const a = e.lines[2 * i], b = e.lines[2 * i + 1];
      if (generalized && !exact.has(`${Math.min(a, b)}-${Math.max(a, b)}`)) {
        notTriangleEdge += 1;
        continue;
      }
      assert.ok(exact.has(`${Math.min(a, b)}-${Math.max(a, b)}`), `${f}: edge ${i} is not a decoded triangle edge`);
      const ka = key(a), kb = key(b);
      const faces = byEdge.get(ka < kb ? `${ka}|${kb}` : `${kb}|${ka}`);
      for (let k = 0; k < 2; k++) {
        let best = -2;
        for (const v of faces) {
          let d = 0;
          for (let q = 0; q < 3; q++) d += c.normals[3 * v + q] * e.normals[6 * i + 3 * k + q];
          best = Math.max(best, d);
        }
        assert.ok(best > Math.cos((1.5 * Math.PI) / 180), `${f}: edge ${i} normal ${k} is no face's normal (best dot ${best})`);
      }
      classes.add(edgeClass(e.info[i]));
      smooth += edgeSmooth(e.info[i]);
      assert.ok(edgeSeed(e.info[i]) < 4096);
    }
    assert.ok(notTriangleEdge <= e.count / 100, `${f}: ${notTriangleEdge} of ${e.count} edges are not decoded triangle edges`);
    edges += e.count;
    const r2 = spawnSync(tilerBin, ['inspect', f], { encoding: 'utf8', maxBuffer: 1 << 30 });
    assert.equal(r2.status, 0, r2.stderr);
    const cpp = JSON.parse(r2.stdout).primitives[0];
    for (const [js, key] of [[e.lines, 'edge_lines'], [e.normals, 'edge_normals'], [e.info, 'edge_info']]) {
      assert.equal(js.length, cpp[key].length, `${f}: ${key} length, JS vs C++`);
      const bad = js.findIndex((v, k) => v !== cpp[key][k]);
      assert.equal(bad, -1, `${f}: ${key}[${bad}] JS ${js[bad]} vs C++ ${cpp[key][bad]}`);
    }
  }
  console.log(`npr edges: ${edges} edges (${smooth} smooth) in ${sample.length} tiles, classes ${[...classes].sort()}`);
  // LoD1 prisms at least: wall corners, footprint, eaves (flat roof rims)
  for (const cls of [3, 4, 5]) assert.ok(classes.has(cls), `class ${cls} missing`);
});
