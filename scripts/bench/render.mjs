#!/usr/bin/env node
// OSMesa render benchmark: ms/frame medians at 512×512 and 1280×720 for the
// Helsinki tileset (merian-render-bench, in-process), plus the warm /thumbnail.png
// round trip through merian-server. Writes <build>/bench/render.json.
//   node scripts/bench/render.mjs [--frames N]
// Env: MERIAN_BUILD_DIR, MERIAN_HELSINKI_TILESET (tests/support/paths.mjs).
import { execFileSync } from 'node:child_process';
import { helsinkiTileset } from '../../tests/support/paths.mjs';
import { startServer } from '../../tests/support/server.mjs';
import { REFERENCE_CAMERA } from '../../tests/e2e/reference_view.mjs';
import { cameraArgs, median, renderBench, requireTileset, writeBenchJson } from './support.mjs';

const frames = Number(process.argv[process.argv.indexOf('--frames') + 1]) || 15;
const bench = renderBench();
const tileset = requireTileset(helsinkiTileset());

const cam = REFERENCE_CAMERA;
const camArgs = cameraArgs(cam);
const osmesa = JSON.parse(execFileSync(bench, ['--tileset', tileset, ...camArgs, '--size', '512x512', '--size', '1280x720', '--frames', String(frames)], { encoding: 'utf8' }));

const server = await startServer({ tilesets: { helsinki: tileset } });
const http = [];
try {
  for (const [w, h] of [[512, 512], [1280, 720]]) {
    const q = new URLSearchParams({ tileset: 'helsinki', style: 'default', w: String(w), h: String(h), ...Object.fromEntries(Object.entries(cam).map(([k, v]) => [k, String(v)])) });
    const url = `${server.url}/thumbnail.png?${q}`;
    const first = await fetch(url);
    if (first.status !== 200) throw new Error(`thumbnail: HTTP ${first.status} ${await first.text()}`);
    await first.arrayBuffer();
    const ms = [];
    for (let i = 0; i < frames; i++) {
      const t0 = performance.now();
      const r = await fetch(url);
      await r.arrayBuffer();
      ms.push(performance.now() - t0);
    }
    http.push({ width: w, height: h, median_ms: median(ms) });
  }
} finally {
  await server.stop();
}

const result = { camera: cam, frames, osmesa: osmesa.results, http_thumbnail: http };
const out = writeBenchJson('render', result);
for (const r of osmesa.results) console.log(`osmesa ${r.width}x${r.height}: ${r.median_ms_rgba.toFixed(1)} ms/frame (rgba), ${r.median_ms_png.toFixed(1)} ms with PNG`);
for (const r of http) console.log(`GET /thumbnail.png ${r.width}x${r.height}: ${r.median_ms.toFixed(1)} ms median (warm)`);
console.log(`wrote ${out}`);
