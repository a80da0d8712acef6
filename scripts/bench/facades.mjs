#!/usr/bin/env node
// Façade benchmark (docs/rendering.md "Façades"): ms/frame with façades off (none)
// against sketch and architectural, in OSMesa (merian-render-bench) and in the browser
// (Chromium SwiftShader, the viewer's measureFrames), at the street-level façade view
// and the bird's-eye reference view of tests/e2e/reference_view.mjs; the share of
// buildings per level of detail in each view; and the bytes per building the façades
// add to the tiles (their parameters are derived by the readers: the tile bytes with
// and without them are the same files).
// The looks are measured in turn, round after round (--rounds), and each figure is the
// median over the rounds, so that a machine whose load drifts favours none of them.
// Writes <build>/bench/facades.json.
//   node scripts/bench/facades.mjs [--frames N] [--rounds R] [--no-browser]
// Env: MERIAN_BUILD_DIR, MERIAN_HELSINKI_TILESET (tests/support/paths.mjs).
import { execFileSync } from 'node:child_process';
import { cpSync, mkdirSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { helsinkiTileset, repoRoot } from '../../tests/support/paths.mjs';
import { FACADE_CAMERA, REFERENCE_CAMERA } from '../../tests/e2e/reference_view.mjs';
import { cameraArgs, median, renderBench, requireTileset, writeBenchJson } from './support.mjs';
import { parseGlb } from '../../client/src/core/glb.js';
import draco3d from 'draco3d';

const arg = (k, d) => (process.argv.includes(k) ? process.argv[process.argv.indexOf(k) + 1] : d);
const frames = Number(arg('--frames', 6));
const rounds = Number(arg('--rounds', 3));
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
  const runs = Object.fromEntries(LOOKS.map((l) => [l, []]));
  for (let r = 0; r < rounds; r++) {
    for (const l of LOOKS) {
      const out = JSON.parse(execFileSync(bench, ['--tileset', tileset, ...cameraArgs(view.camera), '--size', `${view.width}x${view.height}`,
        '--frames', String(frames), '--style', path.join(stylesDir, `bench-facades-${l}.json`)], { encoding: 'utf8' }));
      runs[l].push(out.results[0].median_ms_rgba);
    }
  }
  osmesa[v] = Object.fromEntries(LOOKS.map((l) => [l, median(runs[l])]));
  for (const l of LOOKS) console.log(`osmesa ${v} ${l}: ${osmesa[v][l].toFixed(1)} ms/frame (median of ${rounds} rounds × ${frames} frames)`);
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
        levels[v] = await page.evaluate(() => window.merianViewer.facadeLevelCounts());
        const runs = Object.fromEntries(LOOKS.map((l) => [l, []]));
        for (let r = 0; r < rounds; r++) {
          for (const l of LOOKS) {
            runs[l].push(await page.evaluate(async ([s, k]) => {
              const res = window.merianViewer.setStyle(s);
              if (!res.ok) throw new Error(res.error);
              await window.merianViewer.whenIdle();
              window.merianViewer.measureFrames(1);
              return window.merianViewer.measureFrames(k);
            }, [variant(l), Math.max(2, Math.ceil(frames / 2))]));
          }
        }
        browser[v] = Object.fromEntries(LOOKS.map((l) => [l, median(runs[l])]));
        for (const l of LOOKS) console.log(`browser ${v} ${l}: ${browser[v][l].toFixed(1)} ms/frame (median of ${rounds} rounds)`);
        console.log(`levels ${v}: plain ${levels[v][0]}, bands ${levels[v][1]}, windows ${levels[v][2]} buildings`);
      } finally {
        await context.close();
      }
    }
  } finally {
    await server.stop();
  }
}

// ---- bytes: all but the doors is derived by the readers; the doors are the property
// table's `entrances` column (its values, array offsets and their padding to 8 bytes, and its
// JSON in the property table and the schema) — tests/tiler/stage_helsinki.test.cpp
// measures the same by encoding each leaf with and without it
const report = JSON.parse(readFileSync(path.join(tileset, 'report.json'), 'utf8'));
const n = report.counts.buildings_out;
const draco = await draco3d.createDecoderModule();
let columnBytes = 0, doors = 0, doorBuildings = 0;
const pad8 = (x) => Math.ceil(x / 8) * 8;
(function walk(t) {
  if (t.content && !(t.children ?? []).length && /^tiles\/\d/.test(t.content.uri)) {
    const g = parseGlb(readFileSync(path.join(tileset, t.content.uri)), { draco, name: t.content.uri });
    if (!g.ok) throw new Error(g.error);
    const meta = g.value.json.extensions.EXT_structural_metadata;
    const col = meta.propertyTables[0].properties.entrances;
    if (col) {
      const views = g.value.json.bufferViews;
      columnBytes += pad8(views[col.values].byteLength) + pad8(views[col.arrayOffsets].byteLength);
      columnBytes += JSON.stringify({ entrances: col }).length + JSON.stringify({ entrances: meta.schema.classes.building.properties.entrances }).length;
      for (const e of g.value.propertyTable.properties.entrances) if (e.length) { doorBuildings += 1; doors += e.length; }
    }
  }
  for (const k of t.children ?? []) walk(k);
})(JSON.parse(readFileSync(path.join(tileset, 'tileset.json'), 'utf8')).root);
const facadeBytes = { per_building: columnBytes / n, budget: 40, doors, buildings_with_doors: doorBuildings, tile_bytes_per_building: report.counts.glb_bytes / n };
console.log(`bytes per building: ${facadeBytes.tile_bytes_per_building.toFixed(1)} in the leaves, of which façades ${facadeBytes.per_building.toFixed(2)} (${doors} doors on ${doorBuildings} of ${n} buildings; budget 40)`);

const out = writeBenchJson('facades', { frames, rounds, views: VIEWS, osmesa, browser, levels, bytes: facadeBytes });
console.log(`wrote ${out}`);
