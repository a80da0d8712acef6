// Terrain benchmark: merian-tiler --dem over a sweep of --terrain-error bounds on
// Monaco (data/osm/monaco.osm.gz + the SRTM3 crop, read in place) and, when its
// DEM is there, Andorra; per run the terrain's triangles, its measured vertical
// error (leaves and the whole tree), bytes, and the tiler's time for the ground
// and the terrain per km² of ground. Writes build/bench/terrain.json and
// terrain.svg (measured error vs triangles, one series per dataset).
//   node scripts/bench/terrain.mjs [--tiler build/tiler/merian-tiler] [--data ../shared/data]
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir, loadavg } from 'node:os';
import { join, resolve } from 'node:path';
import { scatter } from './svg_chart.mjs';

const args = process.argv.slice(2);
const opt = (k, d) => (args.includes(`--${k}`) ? args[args.indexOf(`--${k}`) + 1] : d);
const root = resolve(new URL('../..', import.meta.url).pathname);
const tiler = resolve(opt('tiler', join(root, 'build/tiler/merian-tiler')));
const data = resolve(opt('data', process.env.MERIAN_SHARED_DATA || '/work/shared/data'));
const datasets = [
  { name: 'monaco', input: join(root, 'data/osm/monaco.osm.gz'), dem: join(data, 'dem/monaco_srtm3.tif') },
  { name: 'andorra', input: join(data, 'osm/andorra.osm.pbf'), dem: `/vsizip/${join(data, 'dem/N42E001.hgt.zip')}/N42E001.hgt`, demFile: join(data, 'dem/N42E001.hgt.zip') },
];
const bounds = [0.25, 0.5, 1, 2, 4, 8, 16];
const out = join(root, 'build/bench');
mkdirSync(out, { recursive: true });

const runs = [];
for (const d of datasets) {
  if (!existsSync(d.input) || !existsSync(d.demFile ?? d.dem)) {
    console.log(`terrain bench: ${d.name} skipped (${existsSync(d.input) ? d.demFile ?? d.dem : d.input} absent)`);
    continue;
  }
  for (const e of bounds) {
    const dir = join(tmpdir(), `merian-terrain-bench-${process.pid}-${d.name}-${e}`);
    rmSync(dir, { recursive: true, force: true });
    execFileSync(tiler, [d.input, '--dem', d.dem, '--terrain-error', String(e), '--lod1', '-o', dir, '--progress', 'none'], { stdio: ['ignore', 'ignore', 'inherit'] });
    const report = JSON.parse(readFileSync(join(dir, 'report.json'), 'utf8'));
    const tileset = JSON.parse(readFileSync(join(dir, 'tileset.json'), 'utf8'));
    rmSync(dir, { recursive: true, force: true });
    const g = report.terrain;
    const km2 = ((g.spacing * Math.sqrt(g.nodes)) / 1000) ** 2; // ~ the grid's area
    const r = {
      dataset: d.name, bound_m: e, triangles: g.terrain_triangles, tiles: g.terrain_tiles, levels: g.terrain_levels,
      max_error_leaves_m: g.terrain_max_error, tree_error_m: tileset.root.children[1].geometricError,
      glb_bytes: g.terrain_glb_bytes, ground_km2: +km2.toFixed(3), spacing_m: g.spacing,
      dem_ms: report.timings_ms.dem, terrain_ms: report.timings_ms.terrain,
      ms_per_km2: +((report.timings_ms.dem + report.timings_ms.terrain) / km2).toFixed(1),
    };
    runs.push(r);
    console.log(`${d.name} bound ${e} m: ${r.triangles} triangles in ${r.tiles} tiles, leaves' error ${r.max_error_leaves_m.toFixed(3)} m, ${r.glb_bytes} B, ${r.ms_per_km2} ms/km²`);
  }
}
const result = { tiler, load_average_1min: loadavg()[0], runs };
writeFileSync(join(out, 'terrain.json'), JSON.stringify(result, null, 2) + '\n');
writeFileSync(join(out, 'terrain.svg'), scatter({
  title: 'Terrain: measured vertical error of the leaves vs triangles (--terrain-error sweep)',
  xLabel: 'triangles (all terrain tiles)', yLabel: 'largest |mesh − DEM| at the leaves (m)',
  points: runs.map((r) => ({ x: r.triangles, y: r.max_error_leaves_m, label: `${r.bound_m}`, series: r.dataset })),
  colors: { monaco: '#1f77b4', andorra: '#d62728' },
}));
console.log(`wrote ${join(out, 'terrain.json')} and terrain.svg`);
