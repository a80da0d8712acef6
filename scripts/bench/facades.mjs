#!/usr/bin/env node
// Façade benchmark (docs/rendering.md "Façades"): ms/frame with façades off (none)
// against sketch and architectural, in OSMesa (merian-render-bench) and in the browser
// (Chromium SwiftShader, the viewer's measureFrames), at the street-level façade view
// and the bird's-eye reference view of tests/e2e/reference_view.mjs; the share of
// buildings per level of detail in each view; and the bytes per building the façades
// add to the tiles (their parameters are derived by the readers: the tile bytes with
// and without them are the same files).
// Writes <build>/bench/facades.json.
//   node scripts/bench/facades.mjs [--frames N] [--no-browser]
// Env: MERIAN_BUILD_DIR, MERIAN_HELSINKI_TILESET (tests/support/paths.mjs).
import { execFileSync } from 'node:child_process';
import { cpSync, mkdirSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { helsinkiTileset, repoRoot } from '../../tests/support/paths.mjs';
import { FACADE_CAMERA, REFERENCE_CAMERA } from '../../tests/e2e/reference_view.mjs';
import { cameraArgs, renderBench, requireTileset, writeBenchJson } from './support.mjs';

const arg = (k, d) => (process.argv.includes(k) ? process.argv[process.argv.indexOf(k) + 1] : d);
const frames = Number(arg('--frames', 8));
const withBrowser = !process.argv.includes('--no-browser');
const tileset = requireTileset(helsinkiTileset());
const bench = renderBench();

const base = JSON.parse(readFileSync(path.join(repoRoot, 'config', 'styles', 'architectural.json'), 'utf8'));
const LOOKS = ['none', 'sketch', 'architectural'];
const variant = (look) => ({ ...structuredClone(base), name: `bench-facades-${look}`, facades: { ...base.facades, style: look } });
const tmp = mkdtempSync(path.join(os.tmpdir(), 'merian-bench-facades-'));
const stylesDir = path.join(tmp, 'styles');
mkdirSync(stylesDir);
cpSync(path.join(repoRoot, 'config', 'styles'), stylesDir, { recursive: true });
for (const l of LOOKS) writeFileSync(path.join(stylesDir, `bench-facades-${l}.json`), JSON.stringify(variant(l)));

const VIEWS = { street: { camera: FACADE_CAMERA, width: 1280, height: 720 }, reference: { camera: REFERENCE_CAMERA, width: 1280, height: 720 } };

// ---- OSMesa ms/frame
const osmesa = {};
for (const [v, view] of Object.entries(VIEWS)) {
  osmesa[v] = {};
  for (const l of LOOKS) {
    const out = JSON.parse(execFileSync(bench, ['--tileset', tileset, ...cameraArgs(view.camera), '--size', `${view.width}x${view.height}`,
      '--frames', String(frames), '--style', path.join(stylesDir, `bench-facades-${l}.json`)], { encoding: 'utf8' }));
    osmesa[v][l] = out.results[0].median_ms_rgba;
    console.log(`osmesa ${v} ${l}: ${osmesa[v][l].toFixed(1)} ms/frame`);
  }
}

// ---- browser ms/frame, and the levels the viewer chose
let browser = null;
const levels = {};
if (withBrowser) {
  const { startServer } = await import('../../tests/support/server.mjs');
  const { launchBrowser } = await import('../../tests/support/browser.mjs');
  const server = await startServer({ tilesets: { helsinki: tileset }, args: ['--styles-dir', stylesDir] });
  browser = {};
  try {
    for (const [v, view] of Object.entries(VIEWS)) {
      const context = await launchBrowser({ viewport: { width: view.width + 40, height: view.height + 40 }, deviceScaleFactor: 1 });
      try {
        const page = await context.newPage();
        const q = new URLSearchParams({ tileset: 'helsinki', style: 'bench-facades-architectural', w: String(view.width), h: String(view.height),
          ...Object.fromEntries(Object.entries(view.camera).map(([k, x]) => [k, String(x)])) });
        await page.goto(`${server.url}/?${q}`);
        await page.waitForFunction(() => window.merianViewer && typeof window.merianViewer.whenIdle === 'function', null, { timeout: 60000 });
        await page.evaluate(() => window.merianViewer.whenIdle());
        browser[v] = {};
        for (const l of LOOKS) {
          browser[v][l] = await page.evaluate(async ([s, k]) => {
            const r = window.merianViewer.setStyle(s);
            if (!r.ok) throw new Error(r.error);
            await window.merianViewer.whenIdle();
            window.merianViewer.measureFrames(1);
            return window.merianViewer.measureFrames(k);
          }, [variant(l), Math.max(3, Math.ceil(frames / 2))]);
          console.log(`browser ${v} ${l}: ${browser[v][l].toFixed(1)} ms/frame`);
        }
        levels[v] = await page.evaluate(() => window.merianViewer.facadeLevelCounts());
        console.log(`levels ${v}: plain ${levels[v][0]}, bands ${levels[v][1]}, windows ${levels[v][2]} buildings`);
      } finally {
        await context.close();
      }
    }
  } finally {
    await server.stop();
  }
}

// ---- bytes: the façade parameters are derived; nothing in the tiles is theirs
const report = JSON.parse(readFileSync(path.join(tileset, 'report.json'), 'utf8'));
const bytesPerBuilding = report.counts.glb_bytes / report.counts.buildings_out;
const facadeBytes = { per_building: 0, budget: 40, tile_bytes_per_building: bytesPerBuilding };
console.log(`bytes per building: ${bytesPerBuilding.toFixed(1)} in the leaves, of which façades 0 (budget 40)`);

const out = writeBenchJson('facades', { frames, views: VIEWS, osmesa, browser, levels, bytes: facadeBytes });
console.log(`wrote ${out}`);
