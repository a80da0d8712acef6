// Golden outputs of merian-tiler (after tippecanoe's tests/<case>/out/<flags>.json):
// small fixtures of tests/data/tiler tiled with given flags, written as one
// canonical JSON per case — tileset.json, every tile as `merian-tiler inspect`
// decodes it, and report.json without its timings and input paths — under
// tests/data/tiler/golden/<input>/<flags>.json. A diff of these files shows what
// a change did to the tiles. tests/tiler/golden.test.mjs compares;
// `node scripts/update-golden.mjs` regenerates them (CONTRIBUTING.md).
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdtempSync, readFileSync, readdirSync, rmSync, statSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { repoRoot, tilerBin } from '../support/paths.mjs';

const fixtures = path.join(repoRoot, 'tests', 'data', 'tiler');
export const goldenDir = path.join(fixtures, 'golden');

// [input, flags]; a flag value naming a fixture is given as its file name.
export const goldenCases = [
  ['building_parts.geojson', []],
  ['building_parts.geojson', ['--lod1']],
  ['osm_relations.osm', []],
  ['osm_relations.osm', ['--default-roof', 'plausible']],
  // small tiles: inner tiles with generalized levels (the default), and the opt-out
  ['osm_relations.osm', ['--max-features-per-tile', '2']],
  ['osm_relations.osm', ['--max-features-per-tile', '2', '--no-generalize']],
  ['cityjson_small.city.json', []],
  ['cityjson_small.city.json', ['--landmarks', 'cityjson_landmarks.city.json']],
  ['holes_touching_shell.geojson', []],
  ['self_intersecting.geojson', []],
  ['unparseable_tags.geojson', []],
  ['empty.geojson', []],
  ['ground_features.osm', []],
  ['ground_features.osm', ['--no-ground']],
  // tree nodes, rows sharing nodes, a clipped row, a wood with a building, scrub (docs/tile-format.md "Trees")
  ['trees.osm', []],
];

// The file name is the command line's flags: "--lod1" → "lod1", "--a b" → "a=b",
// no flags → "defaults".
export function goldenPath([input, flags]) {
  const parts = [];
  for (let i = 0; i < flags.length; ++i) {
    const name = flags[i].replace(/^--/, '');
    const next = flags[i + 1];
    if (next !== undefined && !next.startsWith('--')) parts.push(`${name}=${next}`), ++i;
    else parts.push(name);
  }
  return path.join(goldenDir, input, `${parts.length ? parts.join('_') : 'defaults'}.json`);
}

// Sorted keys, 2-space indent, trailing newline: stable text for stable data.
export function canonical(value) {
  const sort = (v) => Array.isArray(v) ? v.map(sort)
    : v && typeof v === 'object' ? Object.fromEntries(Object.keys(v).sort().map((k) => [k, sort(v[k])]))
      : v;
  return JSON.stringify(sort(value), null, 2) + '\n';
}

function files(dir, under = '') {
  const out = [];
  for (const name of readdirSync(path.join(dir, under)).sort()) {
    const rel = path.posix.join(under, name);
    if (statSync(path.join(dir, rel)).isDirectory()) out.push(...files(dir, rel));
    else out.push(rel);
  }
  return out;
}

// The object with every array of numbers replaced by {count, sha256} of its canonical text.
function digestArrays(v) {
  if (Array.isArray(v) && v.length > 16 && v.every((x) => typeof x === 'number')) {
    return { count: v.length, sha256: createHash('sha256').update(JSON.stringify(v)).digest('hex') };
  }
  if (Array.isArray(v)) return v.map(digestArrays);
  if (v && typeof v === 'object') return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, digestArrays(x)]));
  return v;
}

function run(args) {
  const r = spawnSync(tilerBin, args, { encoding: 'utf8', maxBuffer: 1 << 28 });
  if (r.status !== 0) throw new Error(`merian-tiler ${args.join(' ')}: exit ${r.status}: ${r.stderr}`);
  return r.stdout;
}

// Tiles the case in a fresh directory and returns its golden text.
export function renderCase([input, flags]) {
  const out = mkdtempSync(path.join(os.tmpdir(), 'merian-golden-'));
  try {
    const resolved = flags.map((f) => (!f.startsWith('--') && existsSync(path.join(fixtures, f)) ? path.join(fixtures, f) : f));
    run([path.join(fixtures, input), ...resolved, '--threads', '1', '-q', '-o', path.join(out, 'ts')]);
    const dir = path.join(out, 'ts');
    const report = JSON.parse(readFileSync(path.join(dir, 'report.json'), 'utf8'));
    delete report.timings_ms;  // wall-clock
    delete report.input.files;  // paths of this checkout
    const tiles = {};
    for (const f of files(dir).filter((f) => f.endsWith('.glb'))) {
      const t = JSON.parse(run(['inspect', path.join(dir, f)]));
      // tree tiles (docs/tile-format.md "Trees"): every instance expanded is megabytes of
      // copies of three prototypes; kept as counts and a digest of each array instead
      if (f.startsWith('tiles/trees/')) t.primitives = digestArrays(t.primitives), t.shadow_volume = digestArrays(t.shadow_volume);
      tiles[f] = t;
    }
    const tileset = JSON.parse(readFileSync(path.join(dir, 'tileset.json'), 'utf8'));
    return canonical({ command: ['merian-tiler', input, ...flags], report, tiles, tileset });
  } finally {
    rmSync(out, { recursive: true, force: true });
  }
}
