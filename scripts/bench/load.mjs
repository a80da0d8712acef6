#!/usr/bin/env node
// Tile loading on the main thread: the viewer opens Helsinki at the reference view
// (Chromium SwiftShader) once parsing on its own thread and once in the worker pool
// (client/src/ui/tile_parser.js), and reports per loaded tile the milliseconds the
// main thread spent on it (parse there + GL upload; viewer loadTimings), the long tasks
// (> 50 ms, PerformanceObserver) while tiles stream in, the input delay of clicks sent
// during loading (event timestamp to handler), and the time to idle. Prints the figures
// and writes <build>/bench/load.json. --baseline ROOT [--baseline-tileset DIR] adds a run
// of another checkout's client and shaders (e.g. the commit before the worker pool; its
// viewer may lack loadTimings, then only long tasks, input delay and idle are compared).
//   node scripts/bench/load.mjs [--runs N] [--baseline ROOT [--baseline-tileset DIR]]
// Env: MERIAN_BUILD_DIR, MERIAN_HELSINKI_TILESET (tests/support/paths.mjs).
import os from 'node:os';
import path from 'node:path';
import { helsinkiTileset } from '../../tests/support/paths.mjs';
import { startServer } from '../../tests/support/server.mjs';
import { launchBrowser } from '../../tests/support/browser.mjs';
import { REFERENCE_CAMERA } from '../../tests/e2e/reference_view.mjs';
import { median, writeBenchJson } from './support.mjs';

const arg = (k) => (process.argv.includes(k) ? process.argv[process.argv.indexOf(k) + 1] : null);
const runs = Number(arg('--runs')) || 3;
const baseline = arg('--baseline');
const [W, H] = [1280, 720];

async function once(context, url, workers) {
  const page = await context.newPage();
  await page.addInitScript((n) => {
    if (n !== null) globalThis.merianParseWorkers = n;
    globalThis.merianLongTasks = [];
    new PerformanceObserver((l) => { for (const e of l.getEntries()) globalThis.merianLongTasks.push(e.duration); })
      .observe({ type: 'longtask', buffered: true });
    // input delay: a click every 50 ms while loading, timed from the event's own timestamp
    globalThis.merianInputDelays = [];
    addEventListener('pointerdown', (e) => globalThis.merianInputDelays.push(performance.now() - e.timeStamp), true);
  }, workers);
  const t0 = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => window.merianViewer && typeof window.merianViewer.whenIdle === 'function', null, { timeout: 60000 });
  let idle = false;
  const done = page.evaluate(() => window.merianViewer.whenIdle()).then(() => { idle = true; });
  while (!idle && Date.now() - t0 < 120000) {
    await page.mouse.move(W / 2, H / 2);
    await page.mouse.down();
    await page.mouse.up();
    await new Promise((r) => setTimeout(r, 50));
  }
  await done;
  const idleMs = Date.now() - t0;
  const r = await page.evaluate(() => ({ timings: window.merianViewer.loadTimings ? window.merianViewer.loadTimings() : [], longTasks: globalThis.merianLongTasks,
    delays: globalThis.merianInputDelays, status: window.merianViewer.status() }));
  await page.close();
  return { ...r, idleMs };
}

const tileset = helsinkiTileset();
const servers = { here: await startServer({ tilesets: { helsinki: tileset } }) };
if (baseline) {
  servers.baseline = await startServer({ tilesets: { helsinki: arg('--baseline-tileset') || tileset },
    args: ['--client-dir', path.join(baseline, 'client'), '--shaders-dir', path.join(baseline, 'shaders'), '--styles-dir', path.join(baseline, 'config', 'styles')] });
}
const context = await launchBrowser({ viewport: { width: W + 40, height: H + 40 }, deviceScaleFactor: 1 });
const out = { load: os.loadavg()[0], view: { ...REFERENCE_CAMERA, w: W, h: H }, runs, baseline, modes: {} };
try {
  const q = new URLSearchParams({ tileset: 'helsinki', style: 'default', w: String(W), h: String(H),
    ...Object.fromEntries(Object.entries(REFERENCE_CAMERA).map(([k, v]) => [k, String(v)])) });
  const modes = [['main_thread', 0, 'here'], ['worker_pool', null, 'here']];
  if (baseline) modes.unshift(['baseline', null, 'baseline']);
  for (const [mode, workers, where] of modes) {
    const url = `${servers[where].url}/?${q}`;
    const rs = [];
    for (let i = 0; i < runs; i++) rs.push(await once(context, url, workers));
    const perTile = rs.flatMap((r) => r.timings.map((t) => t.mainMs));
    const parse = rs.flatMap((r) => r.timings.map((t) => t.parseMs).filter((x) => x !== null));
    const m = {
      tiles_per_run: median(rs.map((r) => r.timings.length)),
      main_ms_per_tile_median: median(perTile),
      main_ms_per_tile_max: perTile.length ? Math.max(...perTile) : null,
      main_ms_per_run_median: median(rs.map((r) => r.timings.reduce((s, t) => s + t.mainMs, 0))),
      parse_ms_per_tile_median: median(parse),
      long_tasks_per_run_median: median(rs.map((r) => r.longTasks.length)),
      long_task_ms_per_run_median: median(rs.map((r) => r.longTasks.reduce((s, x) => s + x, 0))),
      input_delay_ms_median: median(rs.flatMap((r) => r.delays)),
      input_delay_ms_max: Math.max(0, ...rs.flatMap((r) => r.delays)),
      idle_ms_median: median(rs.map((r) => r.idleMs)),
      failed_tiles: rs.reduce((n, r) => n + (r.status.failed ?? 0), 0),
      drawn_tiles_per_run: median(rs.map((r) => r.status.drawn ?? 0)),
    };
    if (m.failed_tiles) throw new Error(`${mode}: ${m.failed_tiles} tiles failed (${JSON.stringify(rs[0].status)})`);
    out.modes[mode] = m;
    console.log(`${mode}: main thread ${m.main_ms_per_tile_median?.toFixed(1)} ms/tile (max ${m.main_ms_per_tile_max?.toFixed(1)}), ` +
      `parse ${m.parse_ms_per_tile_median?.toFixed(1)} ms/tile, long tasks ${m.long_tasks_per_run_median} (${m.long_task_ms_per_run_median?.toFixed(0)} ms), ` +
      `input delay median ${m.input_delay_ms_median?.toFixed(1)} ms max ${m.input_delay_ms_max.toFixed(1)} ms, idle ${m.idle_ms_median} ms`);
  }
} finally {
  await context.close();
  for (const s of Object.values(servers)) await s.stop();
}
const file = writeBenchJson('load', out);
console.log(`wrote ${file}`);
