#!/usr/bin/env node
// Trees (docs/tile-format.md "Trees"): bytes per tree and the instances drawn against
// the trees of the input, on the Helsinki tileset (MERIAN_HELSINKI_TILESET). Every tree
// tile is decoded by the client reader (instances expanded, as the viewer draws them);
// "drawn" counts distinct instance rows with vertices, "input" is report.json's planted
// trees by source. One point per tile: trees in it against its bytes per tree (the
// glTF's fixed part — prototypes, JSON — spread over more trees in fuller tiles).
// Frame time with the trees on against off, the same view (the reference view
// trees-park) in both runners — OSMesa (merian-render-bench) and the viewer in
// Chromium SwiftShader (measureFrames); "off" is the same input tiled with
// --no-trees into <build>/bench/helsinki-no-trees (made when missing or older than
// the tiler). Writes <build>/bench/trees.json and trees.svg.
//   node scripts/bench/trees.mjs [--frames N] [--no-browser] [--no-osmesa]
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { parseGlb } from '../../client/src/core/glb.js';
import { dracoDecoder } from '../../tests/client/helpers/glb_builder.mjs';
import { buildDir, helsinkiTileset, repoRoot, tilerBin } from '../../tests/support/paths.mjs';
import { REFERENCE_VIEWS } from '../../tests/e2e/reference_view.mjs';
import { cameraArgs, median, renderBench, requireTileset, viewerFrameMs, writeBenchJson } from './support.mjs';
import { scatter } from './svg_chart.mjs';

const dir = requireTileset(helsinkiTileset());
const report = JSON.parse(readFileSync(path.join(dir, 'report.json'), 'utf8')).trees;
if (!report) throw new Error(`${dir}: report.json has no trees (tiled with --no-trees?)`);
const draco = await dracoDecoder();
const root = path.join(dir, 'tiles', 'trees');
const tiles = [];
const kinds = {};
for (const x of readdirSync(root)) for (const y of readdirSync(path.join(root, x))) {
  const file = path.join(root, x, y);
  const r = parseGlb(readFileSync(file), { draco, name: file, requireDraco: true });
  if (!r.ok) throw new Error(r.error);
  const c = r.value;
  const drawn = new Set(c.featureIds).size;
  for (const b of c.propertyTable.properties.building) kinds[b] = (kinds[b] || 0) + 1;
  const bytes = statSync(file).size;
  tiles.push({ uri: path.relative(dir, file), trees: c.propertyTable.count, drawn, bytes, bytes_per_tree: bytes / c.propertyTable.count,
    vertices: c.vertexCount, triangles: c.indices.length / 3 });
}
const drawn = tiles.reduce((n, t) => n + t.drawn, 0);
const bytes = tiles.reduce((n, t) => n + t.bytes, 0);
const input = report.by_source.nodes + report.by_source.rows + report.by_source.scattered;
// ---- frame time, trees on against off
const arg = (name) => process.argv.indexOf(name);
const frames = Number(process.argv[arg('--frames') + 1]) || 10;
const view = REFERENCE_VIEWS.find((v) => v.name === 'trees-park');
const off = path.join(buildDir, 'bench', 'helsinki-no-trees');
const fresh = (d) => existsSync(path.join(d, 'tileset.json')) && statSync(path.join(d, 'tileset.json')).mtimeMs > statSync(tilerBin).mtimeMs;
if (!fresh(off)) {
  mkdirSync(path.dirname(off), { recursive: true });
  execFileSync(tilerBin, [path.join(repoRoot, 'data', 'osm', 'Helsinki.osm.pbf'), '--no-trees', '-q', '-o', off], { stdio: 'inherit' });
}
const osmesa = {};
if (arg('--no-osmesa') < 0) {
  const bench = renderBench();
  for (const [name, d] of [['on', dir], ['off', off]]) {
    const r = JSON.parse(execFileSync(bench, ['--tileset', d, ...cameraArgs(view.camera), '--size', `${view.width}x${view.height}`,
      '--frames', String(frames)], { encoding: 'utf8' }));
    osmesa[name] = r.results[0].median_ms_rgba;
    console.log(`osmesa trees ${name}: ${osmesa[name].toFixed(1)} ms/frame (${view.width}x${view.height}, ${view.name})`);
  }
}
const browser = {};
if (arg('--no-browser') < 0) {
  const { startServer } = await import('../../tests/support/server.mjs');
  const { launchBrowser } = await import('../../tests/support/browser.mjs');
  const server = await startServer({ tilesets: { on: dir, off } });
  const context = await launchBrowser({ viewport: { width: view.width + 40, height: view.height + 40 }, deviceScaleFactor: 1 });
  try {
    for (const name of ['on', 'off']) {
      browser[name] = await viewerFrameMs(context, server.url, { tileset: name, style: view.style, w: String(view.width),
        h: String(view.height), ...Object.fromEntries(Object.entries(view.camera).map(([k, v]) => [k, String(v)])) }, frames);
      console.log(`browser trees ${name}: ${browser[name].toFixed(1)} ms/frame (${view.width}x${view.height}, ${view.name})`);
    }
  } finally {
    await context.close();
    await server.stop();
  }
}

const doc = {
  load: os.loadavg()[0],
  view,
  osmesa_ms_per_frame: osmesa,
  browser_ms_per_frame: browser,
  tileset: dir,
  input_trees: input,
  by_source: report.by_source,
  drawn,
  drawn_equals_input: drawn === input,
  tiles: tiles.length,
  bytes,
  bytes_per_tree: bytes / drawn,
  median_tile_bytes_per_tree: median(tiles.map((t) => t.bytes_per_tree)),
  kinds,
  per_tile: tiles,
};
const json = writeBenchJson('trees', doc);
const svg = path.join(buildDir, 'bench', 'trees.svg');
writeFileSync(svg, scatter({
  title: `Helsinki trees: ${drawn} drawn of ${input} in the input, ${(bytes / drawn).toFixed(0)} B per tree`,
  xLabel: 'trees in the tile',
  yLabel: 'bytes per tree',
  points: tiles.map((t) => ({ x: t.trees, y: t.bytes_per_tree, series: 'tree tile' })),
  colors: { 'tree tile': '#2a7' },
}));
console.log(`trees: ${input} in the input (${report.by_source.nodes} nodes, ${report.by_source.rows} row nodes, ${report.by_source.scattered} scattered), ${drawn} drawn, in ${tiles.length} tiles`);
console.log(`trees: ${bytes} B, ${(bytes / drawn).toFixed(1)} B per tree (median tile ${doc.median_tile_bytes_per_tree.toFixed(1)}); kinds ${JSON.stringify(kinds)}`);
console.log(`wrote ${json} and ${svg}`);
if (drawn !== input) process.exitCode = 1;
