// merian-server against nginx on the same files, side by side in one run (loopback):
// wrk over the tileset's .glb files at 16 and 256 keep-alive connections, and
// gzip tileset.json at 16. Rounds alternate which server goes first; the figures
// are medians over the rounds, the ratio is merian / nginx. "All served" means wrk
// saw no connect/read/write error, no timeout (2 s) and no non-2xx answer. Beside
// req/s, each run records the server's CPU time per request (all its processes
// and threads, from /proc): on a machine shared with other work req/s swing with
// the neighbours' load, CPU per request much less.
// nginx and wrk come from Debian and are installed here on first use.
// Writes build/bench/server_vs_nginx.json and prints a table.
//   node scripts/bench/server_vs_nginx.mjs [--rounds 5] [--seconds 5] [--tileset DIR]
import { mkdirSync, mkdtempSync, renameSync, rmSync, writeFileSync, existsSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { startServer } from '../../tests/support/server.mjs';
import { buildDir, helsinkiTileset } from '../../tests/support/paths.mjs';
import { cpuSeconds, ensureTools, glbFiles, median, runWrk, startNginx, totalErrors } from './wrk.mjs';

function arg(name, fallback) {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
}
const ROUNDS = Math.min(Number(arg('rounds', 5)), 50);
const SECONDS = Math.min(Number(arg('seconds', 5)), 120);
const tilesetDir = path.resolve(arg('tileset', helsinkiTileset()));
if (!existsSync(path.join(tilesetDir, 'tileset.json'))) {
  console.error(`bench: no tileset.json in ${tilesetDir} (run scripts/tile-helsinki.sh ${tilesetDir})`);
  process.exit(1);
}

ensureTools();
const work = mkdtempSync(path.join(os.tmpdir(), 'merian-bench-nginx-'));
const tiles = glbFiles(tilesetDir).map((t) => `/tilesets/bench/${t}`);
const loads = [
  { name: 'glb, 16 connections', connections: 16, paths: tiles },
  { name: 'glb, 256 connections', connections: 256, paths: tiles },
  { name: 'gzip tileset.json, 16 connections', connections: 16, paths: ['/tilesets/bench/tileset.json'],
    headers: { 'Accept-Encoding': 'gzip' } },
];

const merian = await startServer({ tilesets: { bench: tilesetDir } });
const nginx = await startNginx({ dir: tilesetDir, name: 'bench', workDir: work });
try {
  const servers = { merian, nginx };
  const pidsOf = { merian: () => [merian.process.pid], nginx: () => nginx.pids() };
  const runs = Object.fromEntries(loads.map((l) => [l.name, { merian: [], nginx: [] }]));
  // Warm the page cache and the gzip copies.
  for (const s of Object.values(servers))
    await runWrk({ base: s.url, paths: [...tiles, '/tilesets/bench/tileset.json'], connections: 4, seconds: 1, scriptDir: work });
  for (let round = 0; round < ROUNDS; round++) {
    for (const load of loads) {
      const order = round % 2 ? ['nginx', 'merian'] : ['merian', 'nginx'];
      for (const who of order) {
        const cpu0 = cpuSeconds(pidsOf[who]());
        const r = await runWrk({ base: servers[who].url, paths: load.paths, connections: load.connections,
          seconds: SECONDS, headers: load.headers, scriptDir: work });
        r.cpu_us_per_request = ((cpuSeconds(pidsOf[who]()) - cpu0) * 1e6) / Math.max(r.requests, 1);
        runs[load.name][who].push(r);
        process.stdout.write(`round ${round + 1}/${ROUNDS} ${load.name} ${who}: ${r.requests_per_second.toFixed(0)} req/s` +
          ` p99 ${r.p99_ms.toFixed(2)} ms, ${r.cpu_us_per_request.toFixed(1)} µs CPU/request, errors ${totalErrors(r.errors)}\n`);
      }
    }
  }
  const summary = loads.map((load) => {
    const pick = (who) => {
      const xs = runs[load.name][who];
      return {
        median_rps: median(xs.map((x) => x.requests_per_second)),
        median_p50_ms: median(xs.map((x) => x.p50_ms)),
        median_p99_ms: median(xs.map((x) => x.p99_ms)),
        median_cpu_us_per_request: median(xs.map((x) => x.cpu_us_per_request)),
        errors: xs.reduce((n, x) => n + totalErrors(x.errors), 0),
        all_served: xs.every((x) => totalErrors(x.errors) === 0),
        runs: xs,
      };
    };
    const m = pick('merian'), n = pick('nginx');
    return { load: load.name, connections: load.connections, merian: m, nginx: n, ratio: m.median_rps / n.median_rps,
      cpu_per_request_ratio: m.median_cpu_us_per_request / n.median_cpu_us_per_request };
  });
  const result = {
    machine: { cpus: os.cpus().length, model: os.cpus()[0]?.model ?? '', loadavg_at_end: os.loadavg() },
    tileset: { dir: tilesetDir, glb_files: tiles.length },
    rounds: ROUNDS, seconds_per_run: SECONDS,
    summary,
  };
  const outDir = path.join(buildDir, 'bench');
  mkdirSync(outDir, { recursive: true });
  const out = path.join(outDir, 'server_vs_nginx.json');
  writeFileSync(out + '.tmp', JSON.stringify(result, null, 2) + '\n');
  renameSync(out + '.tmp', out);
  console.log('\n| load | merian req/s | nginx req/s | ratio | merian p99 | nginx p99 | CPU µs/request merian, nginx | all served (merian, nginx) |');
  console.log('|---|---|---|---|---|---|---|---|');
  for (const s of summary)
    console.log(`| ${s.load} | ${s.merian.median_rps.toFixed(0)} | ${s.nginx.median_rps.toFixed(0)} | ${s.ratio.toFixed(2)} | ` +
      `${s.merian.median_p99_ms.toFixed(2)} ms | ${s.nginx.median_p99_ms.toFixed(2)} ms | ` +
      `${s.merian.median_cpu_us_per_request.toFixed(1)}, ${s.nginx.median_cpu_us_per_request.toFixed(1)} | ${s.merian.all_served}, ${s.nginx.all_served} |`);
  console.log(`medians of ${ROUNDS} rounds of ${SECONDS} s; load average at the end ${os.loadavg().map((x) => x.toFixed(1)).join(' ')}`);
  console.log(`written ${out}`);
} finally {
  await merian.stop();
  await nginx.stop();
  rmSync(work, { recursive: true, force: true });
}
