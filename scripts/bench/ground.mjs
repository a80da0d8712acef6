#!/usr/bin/env node
// Cost of the ground features (docs/tile-format.md "Ground features"): ms per frame with the
// ground on against off, the same view (the reference camera) in both runners —
// OSMesa (merian-render-bench, in-process) and the viewer in Chromium SwiftShader
// (measureFrames) — plus the ground tiles' bytes and triangles. "On" is the Helsinki
// tileset (MERIAN_HELSINKI_TILESET); "off" is the same input tiled with --no-ground
// into <build>/bench/helsinki-no-ground (made when missing or older than the tiler).
// With the Monaco DEM (../shared/data) also Monaco: buildings alone, with the terrain,
// and with the terrain and the ground features draped on it (ground.json `monaco`).
// Writes <build>/bench/ground.json.
//   node scripts/bench/ground.mjs [--frames N] [--no-browser] [--no-osmesa] [--monaco-only]
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, readdirSync, statSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { buildDir, helsinkiTileset, repoRoot, tilerBin } from '../../tests/support/paths.mjs';
import { REFERENCE_CAMERA } from '../../tests/e2e/reference_view.mjs';
import { cameraArgs, renderBench, requireTileset, viewerFrameMs, writeBenchJson } from './support.mjs';

const arg = (name) => process.argv.indexOf(name);
const frames = Number(process.argv[arg('--frames') + 1]) || 10;
const withBrowser = arg('--no-browser') < 0;
const withOsmesa = arg('--no-osmesa') < 0;
const bench = withOsmesa ? renderBench() : null;
const monacoOnly = arg('--monaco-only') >= 0;
const on = monacoOnly ? null : requireTileset(helsinkiTileset());
const off = path.join(buildDir, 'bench', 'helsinki-no-ground');
const fresh = (dir) => existsSync(path.join(dir, 'tileset.json')) && statSync(path.join(dir, 'tileset.json')).mtimeMs > statSync(tilerBin).mtimeMs;
if (!monacoOnly && !fresh(off)) {
  mkdirSync(path.dirname(off), { recursive: true });
  execFileSync(tilerBin, [path.join(repoRoot, 'data', 'osm', 'Helsinki.osm.pbf'), '--no-ground', '-q', '-o', off], { stdio: 'inherit' });
}

const cam = REFERENCE_CAMERA;
const [W, H] = [512, 512];

// ---- the ground tiles themselves
const groundDir = path.join(on ?? '', 'tiles', 'ground');
let groundBytes = 0, groundTiles = 0;
if (on && existsSync(groundDir)) {
  for (const x of readdirSync(groundDir)) for (const y of readdirSync(path.join(groundDir, x))) {
    groundBytes += statSync(path.join(groundDir, x, y)).size;
    groundTiles++;
  }
}
const report = on ? JSON.parse(readFileSync(path.join(on, 'report.json'), 'utf8')).ground || {} : {};

// ms per frame of each named tileset from one camera, in both runners
async function measure(tilesets, cam) {
  const camArgs = cameraArgs(cam);
  const osmesa = {}, browser = {};
  for (const [name, dir] of withOsmesa ? Object.entries(tilesets) : []) {
    const r = JSON.parse(execFileSync(bench, ['--tileset', dir, ...camArgs, '--size', `${W}x${H}`, '--frames', String(frames)], { encoding: 'utf8' }));
    osmesa[name] = r.results[0].median_ms_rgba;
    console.log(`osmesa ${name}: ${osmesa[name].toFixed(1)} ms/frame (${W}x${H})`);
  }
  if (!withBrowser) return { osmesa, browser };
  const { startServer } = await import('../../tests/support/server.mjs');
  const { launchBrowser } = await import('../../tests/support/browser.mjs');
  const server = await startServer({ tilesets });
  const context = await launchBrowser({ viewport: { width: W + 40, height: H + 40 }, deviceScaleFactor: 1 });
  try {
    for (const name of Object.keys(tilesets)) {
      browser[name] = await viewerFrameMs(context, server.url, { tileset: name, style: 'default', w: String(W), h: String(H),
        ...Object.fromEntries(Object.entries(cam).map(([k, v]) => [k, String(v)])) }, frames);
      console.log(`browser ${name}: ${browser[name].toFixed(1)} ms/frame (${W}x${H})`);
    }
  } finally {
    await context.close();
    await server.stop();
  }
  return { osmesa, browser };
}

const helsinki = on ? await measure({ on, off }, cam) : { osmesa: {}, browser: {} };
const osmesa = helsinki.osmesa, browser = helsinki.browser;

// ---- Monaco on its terrain (the SRTM3 crop, read in place; skipped when absent): the
// buildings alone, with the terrain, and with the terrain and the ground draped on it,
// from the harbour view of tests/e2e/reference_terrain.test.mjs
const shared = process.env.MERIAN_SHARED_DATA || path.resolve(repoRoot, '..', 'shared', 'data');
const dem = [path.join(shared, 'dem', 'monaco_srtm3.tif'), '/work/shared/data/dem/monaco_srtm3.tif'].find(existsSync);
let monaco = null;
if (dem) {
  const variants = { plain: ['--no-ground'], terrain: ['--dem', dem, '--no-ground'], terrain_ground: ['--dem', dem] };
  const dirs = {};
  for (const [name, flags] of Object.entries(variants)) {
    dirs[name] = path.join(buildDir, 'bench', `monaco-${name}`);
    if (!fresh(dirs[name])) execFileSync(tilerBin, [path.join(repoRoot, 'data', 'osm', 'monaco.osm.gz'), ...flags, '-q', '-o', dirs[name]], { stdio: 'inherit' });
  }
  const monacoCam = { lon: 7.4205, lat: 43.7285, height: 260, heading: 20, pitch: -40, fov: 50 };
  const m = await measure(dirs, monacoCam);
  monaco = { camera: monacoCam, osmesa_ms_per_frame: m.osmesa, browser_ms_per_frame: m.browser };
} else {
  console.log('ground bench: Monaco skipped (no dem/monaco_srtm3.tif)');
}

const doc = {
  load: os.loadavg()[0], frames, camera: cam, size: [W, H],
  ground: { tiles: groundTiles, bytes: groundBytes, features: report.features, triangles: report.triangles,
    bytes_per_feature: report.features ? groundBytes / report.features : null },
  osmesa_ms_per_frame: osmesa, browser_ms_per_frame: browser, monaco,
};
const out = writeBenchJson('ground', doc);
console.log(`${on ? `ground: ${groundTiles} tiles, ${groundBytes} B, ${report.features} features; ` : ''}wrote ${out}`);
