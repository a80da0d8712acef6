// Helpers of the shard tests (shard_merge.test.mjs, slurm.test.mjs): run the
// tiler, walk a tileset (external tilesets included), read the buildings of
// its leaf tiles.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { tilerBin } from '../support/paths.mjs';

export function tiler(args) {
  return spawnSync(tilerBin, args, { encoding: 'utf8', maxBuffer: 1 << 28 });
}

export function tileOk(args) {
  const r = tiler(args);
  assert.equal(r.status, 0, `merian-tiler ${args.join(' ')}: ${r.stderr}`);
  return r;
}

export const report = (dir) => JSON.parse(readFileSync(path.join(dir, 'report.json'), 'utf8'));

// The content URIs of the leaves (tiles without children) of DIR/tileset.json, relative to DIR.
export function leafUris(dir) {
  const out = [];
  const walk = (tile, base) => {
    const uri = tile.content?.uri;
    if (uri?.endsWith('.json')) {
      const sub = path.join(base, uri);
      walk(JSON.parse(readFileSync(sub, 'utf8')).root, path.dirname(sub));
    } else if (uri && !tile.children?.length) out.push(path.relative(dir, path.join(base, uri)));
    for (const k of tile.children ?? []) walk(k, base);
  };
  walk(JSON.parse(readFileSync(path.join(dir, 'tileset.json'), 'utf8')).root, dir);
  return out.sort();
}

// The source ids of the buildings in the leaf tiles (merian-tiler inspect), sorted;
// the ground's features (tiles/ground/) and the trees (tiles/trees/) are not buildings.
export function leafBuildings(dir) {
  const ids = [];
  for (const uri of leafUris(dir)) {
    if (uri.startsWith('tiles/ground/') || uri.startsWith('tiles/trees/')) continue;
    const r = tileOk(['inspect', path.join(dir, uri)]);
    ids.push(...JSON.parse(r.stdout).properties.properties.source_id);
  }
  return ids.sort();
}
