// merian-server benchmark (loopback only):
//  1. static tile requests per second on ONE keep-alive connection (node http Agent
//     with keepAlive, maxSockets 1), a bounded number of requests over the tileset's
//     .glb files in turn;
//  2. thumbnail latency at 512x512 once warm (first request discarded), median of N.
// Writes build/bench/server.json and prints the figures.
//   node scripts/bench/server.mjs [--requests 2000] [--thumbnails 9] [--tileset DIR]
import http from 'node:http';
import { statSync, existsSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { startServer } from '../../tests/support/server.mjs';
import { helsinkiTileset } from '../../tests/support/paths.mjs';
import { tilesetOrigin } from '../../tests/support/tileset_origin.mjs';
import { glbFiles } from './wrk.mjs';
import { median, writeBenchJson } from './support.mjs';

function arg(name, fallback) {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
}
const REQUESTS = Math.min(Number(arg('requests', 2000)), 100000);
const THUMBNAILS = Math.min(Number(arg('thumbnails', 9)), 100);
const tilesetDir = path.resolve(arg('tileset', helsinkiTileset()));
if (!existsSync(path.join(tilesetDir, 'tileset.json'))) {
  console.error(`bench: no tileset.json in ${tilesetDir} (run scripts/tile-helsinki.sh ${tilesetDir})`);
  process.exit(1);
}

function request(agent, url) {
  return new Promise((resolve, reject) => {
    http.get(url, { agent }, (res) => {
      let bytes = 0;
      res.on('data', (c) => { bytes += c.length; });
      res.on('end', () => resolve({ status: res.statusCode, bytes }));
      res.on('error', reject);
    }).on('error', reject);
  });
}



const srv = await startServer({ tilesets: { bench: tilesetDir } });
try {
  const tiles = glbFiles(tilesetDir, '');
  if (!tiles.length) throw new Error(`no .glb under ${tilesetDir}`);
  const agent = new http.Agent({ keepAlive: true, maxSockets: 1 });
  let sockets = 0;
  agent.on('free', () => {});
  const origCreate = agent.createConnection.bind(agent);
  agent.createConnection = (...a) => { sockets += 1; return origCreate(...a); };

  // Warm the page cache and the connection.
  for (const t of tiles.slice(0, 20)) await request(agent, `${srv.url}/tilesets/bench/${t}`);
  let bytes = 0;
  const t0 = process.hrtime.bigint();
  for (let i = 0; i < REQUESTS; i++) {
    const r = await request(agent, `${srv.url}/tilesets/bench/${tiles[i % tiles.length]}`);
    if (r.status !== 200) throw new Error(`tile request ${i}: HTTP ${r.status}`);
    bytes += r.bytes;
  }
  const seconds = Number(process.hrtime.bigint() - t0) / 1e9;
  agent.destroy();

  const { lon, lat } = tilesetOrigin(tilesetDir);
  const thumbUrl = `${srv.url}/thumbnail.png?tileset=bench&lon=${lon}&lat=${lat}&height=1200&pitch=-50&w=512&h=512`;
  const first = process.hrtime.bigint();
  const cold = await request(false, thumbUrl);
  const coldMs = Number(process.hrtime.bigint() - first) / 1e6;
  const thumbs = [];
  if (cold.status === 200) {
    for (let i = 0; i < THUMBNAILS; i++) {
      const s = process.hrtime.bigint();
      const r = await request(false, thumbUrl);
      if (r.status !== 200) throw new Error(`thumbnail ${i}: HTTP ${r.status}`);
      thumbs.push(Number(process.hrtime.bigint() - s) / 1e6);
    }
  }

  const result = {
    machine: { cpus: os.cpus().length, model: os.cpus()[0]?.model ?? '' },
    tileset: { dir: tilesetDir, glb_files: tiles.length,
      glb_bytes: tiles.reduce((n, t) => n + statSync(path.join(tilesetDir, t)).size, 0) },
    static_tiles: { requests: REQUESTS, connections_opened: sockets, seconds,
      requests_per_second: REQUESTS / seconds, mean_bytes: bytes / REQUESTS,
      megabytes_per_second: bytes / seconds / 1e6 },
    thumbnail_512: cold.status === 200
      ? { first_ms: coldMs, warm_runs: thumbs.length, median_ms: median(thumbs),
        min_ms: Math.min(...thumbs), max_ms: Math.max(...thumbs) }
      : { error: `HTTP ${cold.status}` },
  };
  const out = writeBenchJson('server', result);

  const st = result.static_tiles;
  console.log(`static tiles: ${st.requests} requests on ${st.connections_opened} keep-alive connection(s): ` +
    `${st.requests_per_second.toFixed(0)} req/s, ${st.megabytes_per_second.toFixed(1)} MB/s (mean ${(st.mean_bytes / 1024).toFixed(1)} KiB)`);
  const th = result.thumbnail_512;
  if (th.error) console.log(`thumbnail 512x512: ${th.error}`);
  else console.log(`thumbnail 512x512: first ${th.first_ms.toFixed(0)} ms, warm median ${th.median_ms.toFixed(1)} ms ` +
    `(min ${th.min_ms.toFixed(1)}, max ${th.max_ms.toFixed(1)}, n=${th.warm_runs})`);
  console.log(`written ${out}`);
} finally {
  await srv.stop();
}
