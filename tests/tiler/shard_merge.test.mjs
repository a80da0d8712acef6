// --shard i/N and `merian-tiler merge` (docs/tile-format.md "Shards"): N
// shards and their merge give the buildings (ids and count) and the leaf
// tiles, byte for byte, of one run on the same grid-anchored tree (--shard
// 0/1); a building on a cell border is in exactly one shard; an empty shard is
// a valid empty tileset; merge refuses shards of other options, an incomplete
// set and corrupt shard output, each with its exit code.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, readFileSync, rmSync, truncateSync, statSync, writeFileSync, cpSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { repoRoot, tilerBin } from '../support/paths.mjs';
import { leafBuildings, leafUris, report, tileOk, tiler } from './shards.mjs';

const why = existsSync(tilerBin) ? false : `no ${tilerBin}`;
const helsinki = path.join(repoRoot, 'data/osm/Helsinki.osm.pbf');
const border = path.join(repoRoot, 'tests/data/tiler/shard_border.geojson');
const kExitShardMismatch = 111, kExitShardCorrupt = 112;
let dir;
before(() => { dir = mkdtempSync(path.join(os.tmpdir(), 'merian-shard-')); });
after(() => { if (dir) rmSync(dir, { recursive: true, force: true }); });

function shards(input, n, flags, name) {
  const dirs = [];
  for (let i = 0; i < n; ++i) {
    const out = path.join(dir, `${name}-${i}-of-${n}`);
    tileOk([input, ...flags, '--shard', `${i}/${n}`, '-q', '-o', out]);
    dirs.push(out);
  }
  return dirs;
}

test('four shards plus merge give one run\'s buildings and leaf tiles', { skip: why, timeout: 600_000 }, () => {
  const flags = ['--no-ground'];
  const one = path.join(dir, 'helsinki-one');
  tileOk([helsinki, ...flags, '--shard', '0/1', '-q', '-o', one]);
  const dirs = shards(helsinki, 4, flags, 'helsinki');
  const merged = path.join(dir, 'helsinki-merged');
  tileOk(['merge', '-q', merged, ...dirs]);
  const a = report(one), m = report(merged);
  assert.ok(a.counts.buildings_out > 500, `${a.counts.buildings_out} buildings`);
  // every share holds some of the city (the cells spread over the shares)
  for (const d of dirs) assert.ok(report(d).counts.buildings_out > 0, d);
  for (const k of ['buildings_in', 'buildings_out', 'parts', 'represented_by_parts', 'party_wall_buildings', 'incomplete', 'tiles',
    'vertices', 'triangles', 'outline_edges', 'glb_bytes', 'shadow_casters'])
    assert.equal(m.counts[k], a.counts[k], `counts.${k}`);
  assert.deepEqual(m.fallbacks, a.fallbacks);
  assert.deepEqual(m.incomplete, a.incomplete);
  assert.deepEqual(m.invalid_tags, a.invalid_tags);
  assert.equal(m.merge.shards.length, 4);
  // the same leaves, byte for byte, and so the same buildings
  const leaves = leafUris(one);
  assert.deepEqual(leafUris(merged), leaves);
  for (const uri of leaves) assert.ok(readFileSync(path.join(merged, uri)).equals(readFileSync(path.join(one, uri))), uri);
  const ids = leafBuildings(one);
  assert.equal(ids.length, a.counts.buildings_out);
  assert.deepEqual(leafBuildings(merged), ids);
  assert.equal(new Set(ids).size, ids.length, 'a building in two leaves');
});

test('the ground\'s squares are split among the shards and merged back whole', { skip: why, timeout: 300_000 }, () => {
  const input = path.join(repoRoot, 'tests/data/tiler/ground_features.osm');
  const one = path.join(dir, 'ground-one');
  tileOk([input, '--shard', '0/1', '-q', '-o', one]);
  const merged = path.join(dir, 'ground-merged');
  tileOk(['merge', '-q', merged, ...shards(input, 3, [], 'ground')]);
  const a = report(one), m = report(merged);
  assert.ok(a.ground.tiles > 0);
  assert.equal(m.ground.tiles, a.ground.tiles);
  assert.equal(m.ground.glb_bytes, a.ground.glb_bytes);
  const ground = leafUris(one).filter((u) => u.startsWith('tiles/ground/'));
  assert.deepEqual(leafUris(merged).filter((u) => u.startsWith('tiles/ground/')), ground);
  for (const uri of ground) assert.ok(readFileSync(path.join(merged, uri)).equals(readFileSync(path.join(one, uri))), uri);
  // the trees likewise: every share plants the whole input's, draws its squares; merge sums them
  assert.ok(a.trees.drawn > 0);
  for (const key of ['drawn', 'tiles', 'glb_bytes', 'planted']) assert.equal(m.trees[key], a.trees[key], `trees.${key}`);
  const trees = leafUris(one).filter((u) => u.startsWith('tiles/trees/'));
  assert.deepEqual(leafUris(merged).filter((u) => u.startsWith('tiles/trees/')), trees);
  for (const uri of trees) assert.ok(readFileSync(path.join(merged, uri)).equals(readFileSync(path.join(one, uri))), uri);
});

// The shard count for which the buildings west and east of the border fall in different shards.
function splittingCount() {
  for (let n = 2; n <= 16; ++n) {
    const dirs = shards(border, n, ['--no-ground'], 'border');
    const owner = (id) => dirs.findIndex((d) => leafBuildings(d).includes(id));
    if (owner('west') !== owner('east')) return { n, dirs };
  }
  throw new Error('no shard count up to 16 puts the two sides of the border in different shards');
}

test('a building on a cell border is in exactly one shard; empty shards are valid and merge', { skip: why, timeout: 300_000 }, () => {
  const { n, dirs } = splittingCount();
  const per = dirs.map((d) => leafBuildings(d));
  const all = per.flat().sort();
  assert.deepEqual(all, ['border', 'east', 'east_north', 'west', 'west_north']);
  assert.equal(per.filter((ids) => ids.includes('border')).length, 1);
  // two cells over n ≥ 2 shares: with n > 2 some are empty, else ask for more
  const emptyDirs = n > 2 ? dirs.filter((d, i) => per[i].length === 0) : shards(border, 5, ['--no-ground'], 'border5').filter((d) => report(d).counts.buildings_out === 0);
  assert.ok(emptyDirs.length > 0);
  for (const d of emptyDirs) {
    const r = report(d);
    assert.equal(r.shard.empty, true);
    assert.equal(r.shard.cells, 0);
    const ts = JSON.parse(readFileSync(path.join(d, 'tileset.json'), 'utf8'));
    assert.equal(ts.asset.version, '1.1');
    assert.ok(!ts.root.content && !ts.root.children);
  }
  // run again into its own output: an empty result over an empty output is no shrink
  const again = tiler([border, '--no-ground', '--shard', `${report(emptyDirs[0]).shard.index}/${report(emptyDirs[0]).shard.count}`, '-q', '-o', emptyDirs[0]]);
  assert.equal(again.status, 0, again.stderr);
  const merged = path.join(dir, 'border-merged');
  tileOk(['merge', '-q', merged, ...dirs]);
  assert.deepEqual(leafBuildings(merged), all);
  assert.equal(report(merged).counts.buildings_out, 5);
});

test('merge refuses shards of other options and incomplete sets', { skip: why, timeout: 300_000 }, () => {
  const base = shards(border, 2, ['--no-ground'], 'opts');
  const other = path.join(dir, 'opts-lod1-1-of-2');
  tileOk([border, '--no-ground', '--lod1', '--shard', '1/2', '-q', '-o', other]);
  const out = path.join(dir, 'opts-merged');
  let r = tiler(['merge', out, base[0], other]);
  assert.equal(r.status, kExitShardMismatch, r.stderr);
  assert.match(r.stderr, /other options.*roofs\.lod2/);
  r = tiler(['merge', out, base[0]]);
  assert.equal(r.status, kExitShardMismatch, r.stderr);
  assert.match(r.stderr, /missing: 1/);
  r = tiler(['merge', out, base[0], base[0]]);
  assert.equal(r.status, kExitShardMismatch, r.stderr);
  assert.match(r.stderr, /given twice/);
  const four = shards(border, 4, ['--no-ground'], 'opts4');
  r = tiler(['merge', out, base[0], four[1]]);
  assert.equal(r.status, kExitShardMismatch, r.stderr);
  const plain = path.join(dir, 'opts-plain');
  tileOk([border, '--no-ground', '-q', '-o', plain]);
  r = tiler(['merge', out, plain]);
  assert.equal(r.status, kExitShardMismatch, r.stderr);
  assert.match(r.stderr, /not made with --shard/);
  assert.ok(!existsSync(out), 'a refused merge writes nothing');
});

test('merge rejects corrupt shard output and keeps the previous merge', { skip: why, timeout: 300_000 }, () => {
  const good = shards(border, 2, ['--no-ground'], 'corrupt');
  const out = path.join(dir, 'corrupt-merged');
  tileOk(['merge', '-q', out, ...good]);
  const before = readFileSync(path.join(out, 'tileset.json'));
  const cases = [
    ['a truncated tile', (d) => { const t = path.join(d, leafUris(d)[0]); truncateSync(t, statSync(t).size - 7); }, /truncated/],
    ['a missing tile', (d) => rmSync(path.join(d, leafUris(d)[0])), /missing/],
    ['no tileset.json', (d) => rmSync(path.join(d, 'tileset.json')), /tileset\.json: missing/],
    ['a report that is not JSON', (d) => writeFileSync(path.join(d, 'report.json'), '{"counts": '), /report\.json: not a JSON object/],
  ];
  for (const [what, spoil, message] of cases) {
    const victim = good.map((d) => report(d).counts.buildings_out > 0).indexOf(true);
    const copy = path.join(dir, `spoilt-${cases.findIndex((c) => c[0] === what)}`);
    cpSync(good[victim], copy, { recursive: true });
    spoil(copy);
    const dirs = good.map((d, i) => (i === victim ? copy : d));
    const r = tiler(['merge', out, ...dirs]);
    assert.equal(r.status, kExitShardCorrupt, `${what}: ${r.stderr}`);
    assert.match(r.stderr, message, what);
    assert.ok(readFileSync(path.join(out, 'tileset.json')).equals(before), `${what}: the previous merge was touched`);
  }
});

test('a shard on 1 or 4 threads writes byte-identical tiles', { skip: why, timeout: 300_000 }, () => {
  const outs = [1, 4].map((t) => {
    const out = path.join(dir, `threads-${t}`);
    tileOk([helsinki, '--no-ground', '--shard', '1/4', '--threads', String(t), '-q', '-o', out]);
    return out;
  });
  const uris = leafUris(outs[0]);
  assert.ok(uris.length > 0);
  assert.deepEqual(leafUris(outs[1]), uris);
  assert.ok(readFileSync(path.join(outs[1], 'tileset.json')).equals(readFileSync(path.join(outs[0], 'tileset.json'))));
  for (const uri of uris) assert.ok(readFileSync(path.join(outs[1], uri)).equals(readFileSync(path.join(outs[0], uri))), uri);
  const [a, b] = outs.map(report);
  delete a.timings_ms, delete b.timings_ms;
  assert.deepEqual(b, a);
});
