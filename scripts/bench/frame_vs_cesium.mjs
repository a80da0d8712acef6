#!/usr/bin/env node
// The full NPR frame against CesiumJS's plain one: the same Helsinki tileset, camera
// (the pick camera: 600 m, heading 10, pitch -35), canvas (1280 × 720) and browser
// (headless Chromium, SwiftShader), one after the other in one run. Frames are drawn
// back to back, each followed by a 1-pixel read of the canvas, so a frame's time is
// the time its GL work takes. CesiumJS (npm `cesium`, pinned in package.json) draws
// with its globe, sky, MSAA and FXAA off, with CESIUM_primitive_outline on and off;
// merian draws each shipped style and strokes + shadows together. Also per merian
// pass: ms (each pass timed alone), and per frame of either client: draw calls and
// full-screen passes. Prints the ratios and writes <build>/bench/frame_vs_cesium.json.
//   node scripts/bench/frame_vs_cesium.mjs [--frames N] [--rounds R]
// Env: MERIAN_BUILD_DIR, MERIAN_HELSINKI_TILESET (tests/support/paths.mjs).
import { existsSync, readFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { helsinkiTileset, repoRoot } from '../../tests/support/paths.mjs';
import { startServer } from '../../tests/support/server.mjs';
import { launchBrowser } from '../../tests/support/browser.mjs';
import { cesiumDir, openCesium } from '../../tests/support/cesium_page.mjs';
import { PICK_CAMERA, cameraQuery } from '../../tests/support/pick_points.mjs';
import { median, requireTileset, writeBenchJson } from './support.mjs';

const arg = (k, d) => (process.argv.includes(k) ? Number(process.argv[process.argv.indexOf(k) + 1]) : d);
const frames = arg('--frames', 10);
const rounds = arg('--rounds', 5);
const [W, H] = [1280, 720];
const tileset = requireTileset(helsinkiTileset());
if (!existsSync(path.join(cesiumDir, 'Cesium.js'))) throw new Error(`npm cesium is not installed (${cesiumDir})`);
const style = (n) => JSON.parse(readFileSync(path.join(repoRoot, 'config', 'styles', `${n}.json`), 'utf8'));
const STYLES = {
  default: style('default'),
  hatched: style('hatched'),
  shadows: style('shadows'),
  strokes: style('strokes'),
  'strokes+shadows': { ...style('strokes'), name: 'strokes-shadows', shadows: style('shadows').shadows },
};

// Counts the draw calls of every WebGL2 context of the page, per frame (reset by
// the caller), and which of them draw 3 vertices or fewer without an index buffer:
// full-screen triangles (ours) or quads (CesiumJS's post-process and composite passes).
const COUNT_DRAWS = () => {
  const c = (window.__draws = { calls: 0, fullscreen: 0 });
  const P = WebGL2RenderingContext.prototype;
  for (const name of ['drawArrays', 'drawArraysInstanced']) {
    const f = P[name];
    P[name] = function (mode, first, count, ...rest) {
      c.calls += 1;
      if (count <= 6 && (rest.length === 0 || rest[0] === 1)) c.fullscreen += 1;
      return f.call(this, mode, first, count, ...rest);
    };
  }
  for (const name of ['drawElements', 'drawElementsInstanced', 'drawRangeElements']) {
    const f = P[name];
    P[name] = function (...a) {
      c.calls += 1;
      // CesiumJS draws its full-screen passes as an indexed quad: 6 indices
      if (name === 'drawElements' && a[1] === 6) c.fullscreen += 1;
      return f.apply(this, a);
    };
  }
};

// median over `rounds` of the mean frame time of `frames` back-to-back frames
async function cesiumFrames(page, outline) {
  return page.evaluate(([outline, frames, rounds]) => {
    window.ts.showOutline = outline;
    const gl = viewer.scene.context._gl;
    const px = new Uint8Array(4);
    const frame = () => { viewer.render(); gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px); };
    for (let i = 0; i < 3; i++) frame();
    const ms = [];
    for (let r = 0; r < rounds; r++) {
      const t0 = performance.now();
      for (let i = 0; i < frames; i++) frame();
      ms.push((performance.now() - t0) / frames);
    }
    window.__draws.calls = 0, window.__draws.fullscreen = 0;
    frame();
    return { ms, draws: { ...window.__draws } };
  }, [outline, frames, rounds]);
}

const server = await startServer({ tilesets: { helsinki: tileset }, mounts: { '/cesium': cesiumDir } });
const browser = await launchBrowser({ viewport: { width: W, height: H }, deviceScaleFactor: 1 });
const out = { load: os.loadavg()[0], camera: PICK_CAMERA, size: [W, H], frames, rounds, cesium: {}, merian: {} };
try {
  // ---- CesiumJS
  await browser.addInitScript(COUNT_DRAWS);
  const c = await openCesium({ browser, server, name: 'helsinki', camera: PICK_CAMERA, width: W, height: H });
  if (!c.result.tilesLoaded || c.result.failures.length) throw new Error(`CesiumJS did not load the tileset: ${JSON.stringify(c.result.failures)}`);
  for (const outline of [true, false]) {
    const r = await cesiumFrames(c.page, outline);
    out.cesium[outline ? 'outlines' : 'no_outlines'] = { median_ms: median(r.ms), rounds_ms: r.ms, draw_calls: r.draws.calls, fullscreen_draws: r.draws.fullscreen };
  }
  out.cesium.tiles_loaded = c.result.loaded.length;
  await c.page.close();

  // ---- merian's viewer
  const page = await browser.newPage();
  await page.goto(`${server.url}/?tileset=helsinki&${cameraQuery(PICK_CAMERA)}&w=${W}&h=${H}`);
  await page.waitForFunction(() => window.merianViewer && window.merianViewer.ready, null, { timeout: 60000 });
  await page.evaluate(() => window.merianViewer.whenIdle());
  for (const [name, s] of Object.entries(STYLES)) {
    const r = await page.evaluate(async ([s, frames, rounds]) => {
      const v = window.merianViewer;
      const set = v.setStyle(s);
      if (!set.ok) throw new Error(set.error);
      await v.whenIdle();
      v.measureFrames(3);
      const ms = [];
      for (let i = 0; i < rounds; i++) ms.push(v.measureFrames(frames));
      window.__draws.calls = 0, window.__draws.fullscreen = 0;
      v.measureFrames(1);
      const draws = { ...window.__draws };
      return { ms, draws, passes: v.measurePasses(rounds), drawn: v.status().drawn };
    }, [s, frames, rounds]);
    out.merian[name] = {
      median_ms: median(r.ms), rounds_ms: r.ms, draw_calls: r.draws.calls, fullscreen_draws: r.draws.fullscreen,
      fullscreen_passes: r.passes.filter((p) => p.type === 'fullscreen').length, tiles_drawn: r.drawn, passes: r.passes,
    };
  }
  await page.close();
} finally {
  await browser.close();
  await server.stop();
}

const base = out.cesium.outlines.median_ms;
out.ratios_to_cesium_with_outlines = Object.fromEntries(Object.entries(out.merian).map(([n, m]) => [n, m.median_ms / base]));
const file = writeBenchJson('frame_vs_cesium', out);
const f = (x) => x.toFixed(1).padStart(7);
console.log(`CesiumJS with outlines ${f(base)} ms  (${out.cesium.outlines.draw_calls} draws, ${out.cesium.outlines.fullscreen_draws} full-screen)`);
console.log(`CesiumJS no outlines   ${f(out.cesium.no_outlines.median_ms)} ms  (${out.cesium.no_outlines.draw_calls} draws)`);
for (const [n, m] of Object.entries(out.merian)) {
  console.log(`merian ${n.padEnd(16)}${f(m.median_ms)} ms  ${(m.median_ms / base).toFixed(2)} ×  (${m.draw_calls} draws, ${m.fullscreen_passes} full-screen passes, ${m.tiles_drawn} tiles)`);
  console.log(`    ${m.passes.map((p) => `${p.name} ${p.ms.toFixed(1)}`).join(', ')}`);
}
console.log(`load ${out.load.toFixed(1)}; wrote ${file}`);
