// merian-server soak (a benchmark, not a test): mixed load for --minutes (default
// 10) in slices of --slice seconds — wrk over the .glb files and gzip tileset.json
// at 64 keep-alive connections, while thumbnails (24 views in turn, render cache
// off so each one renders) and /healthz probes run beside it. Per slice: req/s,
// p99, errors, server RSS. Verdict: RSS flat (last slice within 10 % + 16 MiB of
// the first), p99 stable (max slice p99 within 3x the median), 0 errors.
// Writes build/bench/server_soak.json.
//   node scripts/bench/server_soak.mjs [--minutes 10] [--slice 30] [--tileset DIR]
import http from 'node:http';
import { mkdirSync, mkdtempSync, readFileSync, renameSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { startServer } from '../../tests/support/server.mjs';
import { buildDir, helsinkiTileset } from '../../tests/support/paths.mjs';
import { ensureTools, glbFiles, median, rssKiB, runWrk, totalErrors } from './wrk.mjs';
import { tilesetOrigin } from '../../tests/support/tileset_origin.mjs';

function arg(name, fallback) {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
}
const MINUTES = Math.min(Number(arg('minutes', 10)), 120);
const SLICE = Math.min(Number(arg('slice', 30)), 600);
const tilesetDir = path.resolve(arg('tileset', helsinkiTileset()));
if (!existsSync(path.join(tilesetDir, 'tileset.json'))) {
  console.error(`bench: no tileset.json in ${tilesetDir} (run scripts/tile-helsinki.sh ${tilesetDir})`);
  process.exit(1);
}
ensureTools({ wrk: 'wrk' });


function timedGet(url) {
  const t0 = performance.now();
  return new Promise((resolve) => {
    http.get(url, { agent: false }, (res) => {
      res.resume();
      res.on('end', () => resolve({ status: res.statusCode, ms: performance.now() - t0 }));
    }).on('error', () => resolve({ status: 0, ms: performance.now() - t0 }));
  });
}

const work = mkdtempSync(path.join(os.tmpdir(), 'merian-soak-'));
const srv = await startServer({ tilesets: { bench: tilesetDir }, args: ['--thumbnail-cache-mb', '0'] });
const { lon, lat } = tilesetOrigin(tilesetDir);
const paths = [...glbFiles(tilesetDir).map((t) => `/tilesets/bench/${t}`), '/tilesets/bench/tileset.json'];
const slices = [];
let side = { thumbs: [], thumbErrors: 0, probes: [], probeErrors: 0 };
let running = true;
// Beside wrk: one thumbnail at a time over 24 views, and a /healthz probe every 200 ms.
const thumbLoop = (async () => {
  for (let i = 0; running; i++) {
    const r = await timedGet(`${srv.url}/thumbnail.png?tileset=bench&lon=${lon}&lat=${lat}&height=1000&pitch=-50` +
      `&heading=${(i % 24) * 15}&w=256&h=256`);
    if (r.status === 200) side.thumbs.push(r.ms);
    else side.thumbErrors++;
  }
})();
const probeLoop = (async () => {
  while (running) {
    const r = await timedGet(`${srv.url}/healthz`);
    if (r.status === 200) side.probes.push(r.ms);
    else side.probeErrors++;
    await new Promise((res) => setTimeout(res, 200));
  }
})();

try {
  const count = Math.max(1, Math.round((MINUTES * 60) / SLICE));
  for (let s = 0; s < count; s++) {
    const w = await runWrk({ base: srv.url, paths, connections: 64, seconds: SLICE, headers: { 'Accept-Encoding': 'gzip' }, scriptDir: work });
    const slice = {
      slice: s + 1, requests_per_second: w.requests_per_second, p50_ms: w.p50_ms, p99_ms: w.p99_ms,
      errors: totalErrors(w.errors) + side.thumbErrors + side.probeErrors, rss_kib: rssKiB(srv.process.pid),
      thumbnails: side.thumbs.length, thumbnail_median_ms: side.thumbs.length ? median(side.thumbs) : null,
      healthz_median_ms: side.probes.length ? median(side.probes) : null,
      healthz_max_ms: side.probes.length ? Math.max(...side.probes) : null,
    };
    side = { thumbs: [], thumbErrors: 0, probes: [], probeErrors: 0 };
    slices.push(slice);
    console.log(`slice ${slice.slice}/${count}: ${slice.requests_per_second.toFixed(0)} req/s, p99 ${slice.p99_ms.toFixed(2)} ms, ` +
      `errors ${slice.errors}, RSS ${(slice.rss_kib / 1024).toFixed(1)} MiB, ${slice.thumbnails} thumbnails ` +
      `(median ${slice.thumbnail_median_ms?.toFixed(0)} ms), /healthz median ${slice.healthz_median_ms?.toFixed(1)} ms max ${slice.healthz_max_ms?.toFixed(1)} ms`);
  }
} finally {
  running = false;
  await Promise.all([thumbLoop, probeLoop]);
  await srv.stop();
  rmSync(work, { recursive: true, force: true });
}

const first = slices[0], last = slices[slices.length - 1];
const p99s = slices.map((s) => s.p99_ms);
const verdict = {
  rss_first_mib: first.rss_kib / 1024, rss_last_mib: last.rss_kib / 1024,
  rss_max_mib: Math.max(...slices.map((s) => s.rss_kib)) / 1024,
  rss_flat: last.rss_kib <= first.rss_kib * 1.1 + 16 * 1024,
  p99_median_ms: median(p99s), p99_max_ms: Math.max(...p99s),
  p99_stable: Math.max(...p99s) <= 3 * median(p99s),
  errors: slices.reduce((n, s) => n + s.errors, 0),
  requests_per_second_median: median(slices.map((s) => s.requests_per_second)),
  thumbnails: slices.reduce((n, s) => n + s.thumbnails, 0),
};
const result = { machine: { cpus: os.cpus().length, loadavg_at_end: os.loadavg() }, minutes: MINUTES, slice_seconds: SLICE,
  slices, verdict };
const outDir = path.join(buildDir, 'bench');
mkdirSync(outDir, { recursive: true });
const out = path.join(outDir, 'server_soak.json');
writeFileSync(out + '.tmp', JSON.stringify(result, null, 2) + '\n');
renameSync(out + '.tmp', out);
console.log(`soak ${MINUTES} min: median ${verdict.requests_per_second_median.toFixed(0)} req/s; RSS ${verdict.rss_first_mib.toFixed(1)} → ` +
  `${verdict.rss_last_mib.toFixed(1)} MiB (max ${verdict.rss_max_mib.toFixed(1)}; flat: ${verdict.rss_flat}); p99 median ` +
  `${verdict.p99_median_ms.toFixed(2)} ms, max ${verdict.p99_max_ms.toFixed(2)} ms (stable: ${verdict.p99_stable}); ` +
  `${verdict.thumbnails} thumbnails; errors ${verdict.errors}`);
console.log(`written ${out}`);
