// Every tile of the real Helsinki tileset parses with the client reader: feature
// count = property table rows, outline indices < vertex count, feature ids in range.
// Needs MERIAN_HELSINKI_TILESET (the test script tiles it first); skipped otherwise.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, existsSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { parseGlb, SURFACE_NAMES } from '../../client/src/core/glb.js';
import { loadTileset, TileState } from '../../client/src/core/tileset.js';
import { makeFileFetch } from './helpers/file_fetch.mjs';
import { dracoDecoder } from './helpers/glb_builder.mjs';

const dir = process.env.MERIAN_HELSINKI_TILESET;
// Unset: skipped. Set but not there (tiling failed): the test fails, as it should.
const skip = !dir ? 'MERIAN_HELSINKI_TILESET is not set (tile Helsinki first)' : false;

test('every Helsinki tile parses and is consistent', { skip }, async () => {
  assert.ok(existsSync(path.join(dir, 'tileset.json')), `no tileset.json in ${dir}`);
  const draco = await dracoDecoder();
  const r = await loadTileset(pathToFileURL(path.join(path.resolve(dir), 'tileset.json')).href, { fetch: makeFileFetch() });
  assert.ok(r.ok, r.error);
  const ts = r.value;
  const content = ts.tiles.filter((t) => t.contentUrl);
  assert.ok(content.length > 0, 'tileset has content tiles');
  let empty = 0, generalized = 0;
  let features = 0, vertices = 0, triangles = 0, lines = 0, bytes = 0;
  let groundTiles = 0, groundRows = 0, treeTiles = 0, trees = 0;
  const sources = new Set();
  const t0 = performance.now();
  for (const tile of content) {
    const buf = readFileSync(new URL(tile.contentUrl));
    bytes += buf.length;
    const g = parseGlb(buf, { draco, name: tile.contentUri, requireDraco: true });
    assert.ok(g.ok, g.error);
    const c = g.value;
    if (tile.contentUri.startsWith('tiles/ground/')) {
      // ground tiles (docs/tile-format.md "Ground features"): a feature clipped by the squares is
      // in each square it touches; every vertex carries a ground class, every row its OSM id
      groundTiles++;
      groundRows += c.featureCount;
      assert.equal(c.propertyTable.count, c.featureCount, `${tile.contentUri}: rows vs features`);
      for (const s of c.surfaces) assert.ok(s >= 3 && s < SURFACE_NAMES.length, `${tile.contentUri}: surface ${s} is no ground class`);
      for (const [i, b] of c.propertyTable.properties.building.entries()) {
        assert.match(b, /^ground:(street|rail|pedestrian|water|green|wood)$/, `${tile.contentUri}: row ${i}`);
        assert.match(c.propertyTable.properties.source_id[i], /^((way|relation)\/\d+|coastline)$/, `${tile.contentUri}: row ${i}`);
      }
      continue;
    }
    if (tile.contentUri.startsWith('tiles/trees/')) {
      // tree tiles (docs/tile-format.md "Trees"): one row per instance, every instance drawn
      treeTiles++;
      trees += c.propertyTable.count;
      for (const b of c.propertyTable.properties.building) assert.match(b, /^tree:(conifer|broadleaf|shrub)$/, `${tile.contentUri}: row`);
      assert.equal(new Set(c.featureIds).size, c.propertyTable.count, `${tile.contentUri}: instances drawn vs rows`);
      assert.ok(c.shadowVolume && c.shadowVolume.indices.length > 0, `${tile.contentUri}: no shadow volume`);
      assert.ok(c.nprEdges, `${tile.contentUri}: no edge records`);
      continue;
    }
    assert.ok(c.featureCount > 0, `${tile.contentUri}: no features`);
    assert.ok(c.propertyTable.count >= c.featureCount, `${tile.contentUri}: rows vs features`);
    assert.deepEqual(g.warnings, [], `${tile.contentUri}: warnings`);
    assert.ok(c.outlineIndices && c.outlineIndices.length > 0, `${tile.contentUri}: no outline`);
    let maxOutline = 0;
    for (const i of c.outlineIndices) if (i > maxOutline) maxOutline = i;
    assert.ok(maxOutline < c.vertexCount, `${tile.contentUri}: outline index ${maxOutline} ≥ ${c.vertexCount}`);
    // Every feature has vertices, unless the tiler says why not (a building drawn by
    // its building:part features, or one without a usable footprint).
    const seen = new Set();
    for (const f of c.featureIds) seen.add(f);
    assert.equal(seen.size, c.featureCount, `${tile.contentUri}: featureCount is the distinct ids of the vertices`);
    for (let i = 0; i < c.propertyTable.count; i++) {
      if (seen.has(i)) continue;
      const fb = c.propertyTable.properties.fallbacks[i];
      assert.match(fb, /represented_by_parts|no_footprint/, `${tile.contentUri}: feature ${i} (${c.propertyTable.properties.source_id[i]}) has no vertices and no reason`);
      empty += 1;
    }
    for (const key of ['source_id', 'name', 'height', 'min_height', 'levels', 'building', 'roof_shape', 'fallbacks']) {
      assert.ok(key in c.propertyTable.properties, `${tile.contentUri}: property ${key}`);
    }
    // A generalized inner tile (docs/tile-format.md "Levels") depicts buildings of its
    // leaves again: source ids are unique among the leaves, and features are counted there.
    const leaf = !('members' in c.propertyTable.properties);
    if (!leaf) generalized += 1;
    if (leaf) {
      for (const s of c.propertyTable.properties.source_id) {
        assert.ok(!sources.has(s), `${s} appears in two leaves`);
        sources.add(s);
      }
    }
    // Contents lie inside their tile's bounding box (root frame), with 1 m slack.
    const m = tile.contentMatrix;
    const b = tile.box;
    for (let v = 0; v < c.vertexCount; v += 97) {
      const [x, y, z] = [c.positions[3 * v], c.positions[3 * v + 1], c.positions[3 * v + 2]];
      const p = [m[0] * x + m[4] * y + m[8] * z + m[12], m[1] * x + m[5] * y + m[9] * z + m[13], m[2] * x + m[6] * y + m[10] * z + m[14]];
      for (const a of b.axes) {
        const len = Math.hypot(...a);
        const t = ((p[0] - b.center[0]) * a[0] + (p[1] - b.center[1]) * a[1] + (p[2] - b.center[2]) * a[2]) / len;
        assert.ok(Math.abs(t) <= len + 1, `${tile.contentUri}: vertex ${v} outside the bounding box`);
      }
    }
    if (leaf) features += c.propertyTable.count;
    vertices += c.vertexCount; triangles += c.indices.length / 3; lines += c.outlineIndices.length / 2;
  }
  const ms = performance.now() - t0;
  const report = path.join(dir, 'report.json');
  if (existsSync(report)) {
    const rep = JSON.parse(readFileSync(report, 'utf8'));
    if (rep.counts && Number.isInteger(rep.counts.buildings_out)) assert.equal(features, rep.counts.buildings_out, 'features = report buildings_out');
  }
  assert.equal(sources.size, features);
  assert.ok(groundTiles > 0 && groundRows > 0, 'Helsinki has ground tiles');
  if (existsSync(report)) {
    const rep = JSON.parse(readFileSync(report, 'utf8'));
    assert.equal(trees, rep.trees.drawn, 'tree instances = report trees.drawn');
    assert.equal(rep.trees.drawn, rep.trees.planted, 'every planted tree is drawn');
    assert.equal(treeTiles, rep.trees.tiles);
  }
  console.log(`# helsinki trees: ${treeTiles} tiles, ${trees} trees`);
  assert.ok(generalized > 0, 'inner tiles carry generalized levels (the default)');
  console.log(`# helsinki ground: ${groundTiles} tiles, ${groundRows} rows`);
  console.log(`# helsinki: ${content.length} tiles (${generalized} generalized), ${features} features, ${vertices} vertices, ${triangles} triangles, ${lines} outline lines, ${empty} features without geometry, ${(bytes / 1e6).toFixed(2)} MB, parsed in ${ms.toFixed(0)} ms`);
  assert.ok(ts.tiles.every((t) => t.state === TileState.UNLOADED));
});
