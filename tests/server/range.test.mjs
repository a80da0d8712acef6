// Byte ranges (RFC 9110 §14): 206 with Content-Range, 416 when unsatisfiable,
// If-Range, HEAD; a 304 without a body or Content-Length (§15.4.5); and files
// streamed, not loaded: a 1 GiB file sent whole adds little to the server's RSS.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, mkdirSync, writeFileSync, readFileSync, rmSync, openSync, ftruncateSync, closeSync, writeSync } from 'node:fs';
import http from 'node:http';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { startServer } from '../support/server.mjs';
import { get, exchange } from './http-helpers.mjs';

const GIB = 1024 ** 3;
let srv;
let dir;
const glb = Buffer.from(Array.from({ length: 5000 }, (_, i) => (i * 31) & 255));

before(async () => {
  dir = mkdtempSync(path.join(tmpdir(), 'merian-range-'));
  mkdirSync(path.join(dir, 'tiles'));
  writeFileSync(path.join(dir, 'tiles', 'a.glb'), glb);
  writeFileSync(path.join(dir, 'tileset.json'), JSON.stringify({ asset: { version: '1.1' }, pad: 'p'.repeat(4000) }));
  // A sparse 1 GiB file with a marker at its end.
  const fd = openSync(path.join(dir, 'tiles', 'big.glb'), 'w');
  ftruncateSync(fd, GIB);
  writeSync(fd, Buffer.from('THE-END!'), 0, 8, GIB - 8);
  closeSync(fd);
  srv = await startServer({ tilesets: { t: dir } });
});
after(async () => {
  await srv?.stop();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

const url = () => `${srv.url}/tilesets/t/tiles/a.glb`;

test('Range gives 206 with Content-Range and exactly those bytes', async () => {
  const whole = await get(url());
  assert.equal(whole.status, 200);
  assert.equal(whole.headers['accept-ranges'], 'bytes');
  for (const [range, first, last] of [['bytes=10-19', 10, 19], ['bytes=4990-', 4990, 4999], ['bytes=-7', 4993, 4999],
    ['bytes=0-0', 0, 0], ['bytes=100-999999', 100, 4999]]) {
    const r = await get(url(), { Range: range });
    assert.equal(r.status, 206, range);
    assert.equal(r.headers['content-range'], `bytes ${first}-${last}/5000`, range);
    assert.equal(Number(r.headers['content-length']), last - first + 1, range);
    assert.deepEqual(r.body, glb.subarray(first, last + 1), range);
    assert.equal(r.headers.etag, whole.headers.etag, 'same representation, same validator');
    assert.equal(r.headers['cache-control'], whole.headers['cache-control']);
  }
});

test('unsatisfiable ranges are 416 with Content-Range: bytes */size and a JSON reason', async () => {
  for (const range of ['bytes=5000-', 'bytes=9999-10000', 'bytes=-0']) {
    const r = await get(url(), { Range: range });
    assert.equal(r.status, 416, range);
    assert.equal(r.headers['content-range'], 'bytes */5000');
    assert.match(r.headers['content-type'], /^application\/json/);
    assert.match(JSON.parse(r.body).reason, /outside/);
  }
});

test('ignored ranges and If-Range give the whole file', async () => {
  for (const range of ['bytes=0-1,5-6', 'bytes=9-2', 'lines=1-2', 'bytes=x']) {
    const r = await get(url(), { Range: range });
    assert.equal(r.status, 200, range);
    assert.deepEqual(r.body, glb, range);
  }
  const etag = (await get(url())).headers.etag;
  assert.equal((await get(url(), { Range: 'bytes=0-9', 'If-Range': etag })).status, 206);
  const stale = await get(url(), { Range: 'bytes=0-9', 'If-Range': '"old"' });
  assert.equal(stale.status, 200);
  assert.deepEqual(stale.body, glb);
});

test('HEAD with Range: 206 headers, no body; a Range disables gzip', async () => {
  const r = await exchange(srv.port, 'HEAD /tilesets/t/tiles/a.glb HTTP/1.1\r\nHost: t\r\nRange: bytes=0-99\r\n\r\n',
    { expect: 1, headOnly: [true] });
  assert.equal(r.responses[0].status, 206);
  assert.equal(r.responses[0].headers['content-length'], '100');
  const ts = await get(`${srv.url}/tilesets/t/tileset.json`, { 'Accept-Encoding': 'gzip', Range: 'bytes=0-9' });
  assert.equal(ts.status, 206);
  assert.equal(ts.headers['content-encoding'], undefined);
  assert.equal(ts.body.toString(), readFileSync(path.join(dir, 'tileset.json'), 'utf8').slice(0, 10));
});

test('a 304 has neither a body nor a Content-Length', async () => {
  const etag = (await get(url())).headers.etag;
  const r = await exchange(srv.port,
    `GET /tilesets/t/tiles/a.glb HTTP/1.1\r\nHost: t\r\nIf-None-Match: ${etag}\r\n\r\nGET /healthz HTTP/1.1\r\nHost: t\r\n\r\n`,
    { expect: 2 });
  assert.equal(r.responses[0].status, 304);
  assert.equal(r.responses[0].headers['content-length'], undefined);
  assert.equal(r.responses[0].headers.etag, etag);
  assert.equal(r.responses[1].status, 200, 'the next response follows the 304 head directly');
});

function rssKiB(pid) {
  const m = /VmRSS:\s+(\d+) kB/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'));
  return Number(m[1]);
}

test('a 1 GiB file is streamed: whole and correct, the server RSS grows by < 64 MiB', async () => {
  const pid = srv.process.pid;
  const before = rssKiB(pid);
  let peak = before;
  const sampler = setInterval(() => { peak = Math.max(peak, rssKiB(pid)); }, 20);
  let bytes = 0;
  let tail = Buffer.alloc(0);
  const status = await new Promise((resolve, reject) => {
    http.get(`${srv.url}/tilesets/t/tiles/big.glb`, { agent: false }, (res) => {
      res.on('data', (c) => { bytes += c.length; tail = c.length >= 8 ? c.subarray(c.length - 8) : Buffer.concat([tail, c]).subarray(-8); });
      res.on('end', () => resolve(res.statusCode));
      res.on('error', reject);
    }).on('error', reject);
  });
  clearInterval(sampler);
  peak = Math.max(peak, rssKiB(pid));
  assert.equal(status, 200);
  assert.equal(bytes, GIB);
  assert.equal(tail.toString(), 'THE-END!');
  assert.ok(peak - before < 64 * 1024, `RSS ${before} → peak ${peak} KiB`);
  const end = await get(`${srv.url}/tilesets/t/tiles/big.glb`, { Range: `bytes=${GIB - 8}-` });
  assert.equal(end.status, 206);
  assert.equal(end.body.toString(), 'THE-END!');
});
