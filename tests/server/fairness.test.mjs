// No client starves another: a fresh client is answered within 100 ms while 256
// keep-alive clients and 64 slowloris sockets hold connections; a request head
// trickled one byte at a time is cut off by its per-request deadline (not reset
// by each byte), while an idle keep-alive connection is left alone; a thumbnail
// flood gets 503 + Retry-After beyond the render queue and /healthz and tiles
// stay fast meanwhile.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, mkdirSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import net from 'node:net';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { startServer } from '../support/server.mjs';
import { helsinkiTileset } from '../support/paths.mjs';
import { get, parseResponses } from './http-helpers.mjs';
import { tilesetOrigin } from '../support/tileset_origin.mjs';

const HEADER_TIMEOUT_MS = 1500;
let srv;
let dir;

before(async () => {
  dir = mkdtempSync(path.join(tmpdir(), 'merian-fair-'));
  mkdirSync(path.join(dir, 'tiles'));
  writeFileSync(path.join(dir, 'tileset.json'), '{"asset":{"version":"1.1"}}');
  writeFileSync(path.join(dir, 'tiles', 'a.glb'), Buffer.alloc(20000, 7));
  srv = await startServer({ tilesets: { t: dir }, args: ['--header-timeout-ms', String(HEADER_TIMEOUT_MS)] });
});
after(async () => {
  await srv?.stop();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// A keep-alive client: one socket, requests one at a time.
function keepAliveClient(port) {
  const sock = net.connect(port, '127.0.0.1');
  let buf = Buffer.alloc(0);
  let waiting = null;
  sock.on('data', (c) => {
    buf = Buffer.concat([buf, c]);
    const { responses, rest } = parseResponses(buf);
    if (responses.length && waiting) {
      buf = rest;
      const w = waiting;
      waiting = null;
      w.resolve(responses[0]);
    }
  });
  sock.on('error', (e) => waiting?.reject(e));
  const ready = new Promise((resolve, reject) => { sock.once('connect', resolve); sock.once('error', reject); });
  return {
    ready,
    sock,
    get(target) {
      return new Promise((resolve, reject) => {
        waiting = { resolve, reject };
        sock.write(`GET ${target} HTTP/1.1\r\nHost: t\r\n\r\n`);
      });
    },
  };
}

// A slowloris socket: a request head that never ends, one byte every `everyMs`.
function slowloris(port, everyMs) {
  const sock = net.connect(port, '127.0.0.1');
  const head = 'GET /tilesets/t/tileset.json HTTP/1.1\r\nHost: t\r\nX-Slow: ' + 'z'.repeat(10000);
  let i = 0;
  let timer = null;
  const state = { closed: false, data: Buffer.alloc(0), closedAt: 0, sock };
  sock.on('connect', () => {
    timer = setInterval(() => { if (!state.closed && i < head.length) sock.write(head[i++]); }, everyMs);
  });
  sock.on('data', (c) => { state.data = Buffer.concat([state.data, c]); });
  const end = () => { if (!state.closed) { state.closed = true; state.closedAt = performance.now(); clearInterval(timer); } };
  sock.on('close', end);
  sock.on('error', end);
  state.stop = () => { clearInterval(timer); sock.destroy(); };
  return state;
}

async function probe(url) {
  const t0 = performance.now();
  const r = await get(url);
  return { ms: performance.now() - t0, status: r.status };
}

test('a fresh client is answered within 100 ms beside 256 keep-alive clients and 64 slowloris sockets', async () => {
  const clients = Array.from({ length: 256 }, () => keepAliveClient(srv.port));
  await Promise.all(clients.map((c) => c.ready));
  const first = await Promise.all(clients.map((c) => c.get('/tilesets/t/tiles/a.glb')));
  assert.ok(first.every((r) => r.status === 200), 'every keep-alive client was served');
  const lorises = Array.from({ length: 64 }, () => slowloris(srv.port, 100));
  try {
    await sleep(300);
    const probes = [];
    for (let i = 0; i < 10; i++) {
      probes.push(await probe(`${srv.url}/healthz`));
      await sleep(20);
    }
    assert.ok(probes.every((p) => p.status === 200));
    const fast = probes.filter((p) => p.ms < 100).length;
    const ms = probes.map((p) => p.ms.toFixed(1)).join(', ');
    assert.ok(fast >= 9, `probes under 100 ms: ${fast}/10 (${ms})`);
    assert.ok(probes.every((p) => p.ms < 1000), `no probe over 1 s (${ms})`);
    // The held connections are still good.
    const again = await Promise.all(clients.map((c) => c.get('/tilesets/t/tileset.json')));
    assert.ok(again.every((r) => r.status === 200), 'every keep-alive client is served again');
  } finally {
    for (const l of lorises) l.stop();
    for (const c of clients) c.sock.destroy();
  }
});

test('slowloris: a head trickled byte by byte is cut off by its deadline, with a 408', async () => {
  const t0 = performance.now();
  const l = slowloris(srv.port, 50);
  while (!l.closed && performance.now() - t0 < 6000) await sleep(50);
  l.stop();
  const took = l.closedAt - t0;
  assert.ok(l.closed, 'the server closed the connection');
  assert.ok(took >= HEADER_TIMEOUT_MS - 100 && took < HEADER_TIMEOUT_MS + 1500,
    `closed after ${took.toFixed(0)} ms (deadline ${HEADER_TIMEOUT_MS} ms, although a byte came every 50 ms)`);
  const { responses } = parseResponses(l.data);
  assert.equal(responses[0]?.status, 408);
  assert.match(JSON.parse(responses[0].body).reason, /not received within/);
});

test('an idle keep-alive connection outlives the header deadline and is served', async () => {
  const c = keepAliveClient(srv.port);
  await c.ready;
  assert.equal((await c.get('/healthz')).status, 200);
  await sleep(HEADER_TIMEOUT_MS + 500);
  assert.equal((await c.get('/tilesets/t/tileset.json')).status, 200);
  c.sock.destroy();
});


test('a thumbnail flood: 503 + Retry-After beyond the queue, /healthz and tiles stay fast', async (t) => {
  const helsinki = helsinkiTileset();
  if (!existsSync(path.join(helsinki, 'tileset.json'))) {
    if (process.env.MERIAN_HELSINKI_TILESET) assert.fail(`no tileset at ${helsinki}`);
    return t.skip('no Helsinki tileset');
  }
  const busy = await startServer({ tilesets: { helsinki, t: dir },
    args: ['--thumbnail-concurrency', '1', '--thumbnail-queue', '3', '--thumbnail-cache-mb', '0'] });
  try {
    const { lon, lat } = tilesetOrigin(helsinki);
    // Distinct views, so that no two requests share a render.
    const urls = Array.from({ length: 16 }, (_, i) => `${busy.url}/thumbnail.png?tileset=helsinki&lon=${lon}&lat=${lat}` +
      `&height=900&pitch=-50&heading=${i * 7}&w=384&h=384`);
    let flooding = true;
    const flood = Promise.all(urls.map((u) => get(u))).finally(() => { flooding = false; });
    const probes = [];
    let depthSeen = 0;
    while (flooding) {
      probes.push(await probe(`${busy.url}/healthz`));
      probes.push(await probe(`${busy.url}/tilesets/t/tiles/a.glb`));
      const m = (await get(`${busy.url}/metrics`)).body.toString();
      depthSeen = Math.max(depthSeen, Number(/^merian_render_queue_depth (\S+)$/m.exec(m)?.[1] ?? 0));
      await sleep(25);
    }
    const results = await flood;
    const codes = results.map((r) => r.status);
    assert.ok(codes.every((c) => c === 200 || c === 503), `${codes}`);
    assert.ok(codes.filter((c) => c === 200).length >= 4, `the queue's worth rendered: ${codes}`);
    assert.ok(codes.includes(503), `the rest were turned away: ${codes}`);
    for (const r of results.filter((x) => x.status === 503)) assert.equal(r.headers['retry-after'], '1');
    assert.ok(depthSeen >= 1, `/metrics showed the queue (max depth ${depthSeen})`);
    const ms = probes.map((p) => p.ms).sort((a, b) => a - b);
    const median = ms[Math.floor(ms.length / 2)];
    assert.ok(probes.every((p) => p.status === 200));
    // Bounds with room for a CI machine that runs other tests at the same time.
    assert.ok(median < 100, `median probe ${median.toFixed(1)} ms during the flood`);
    assert.ok(ms[ms.length - 1] < 1000, `slowest probe ${ms[ms.length - 1].toFixed(1)} ms during the flood`);
  } finally {
    await busy.stop();
  }
});
