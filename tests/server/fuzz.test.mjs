// A seeded fuzz of merian-server over the request classes that broke servers
// before: invalid UTF-8, CR/LF, traversal encodings, extreme thumbnail parameters,
// malformed HTTP and pipelining. Every answer must be < 500, every error JSON with
// a reason, no byte may come from outside the served roots, and the server must
// still be up at the end. Deterministic: the same seed gives the same requests.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, mkdirSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { startServer } from '../support/server.mjs';
import { exchange, get } from './http-helpers.mjs';

const SEED = 20261217;
const SECRET = 'merian-fuzz-secret-' + process.pid;
const FILES = 8; // tileset files f0..f7.txt, each naming itself, for pipelining order
let srv;
let base;

before(async () => {
  base = mkdtempSync(path.join(tmpdir(), 'merian-fuzz-'));
  const ts = path.join(base, 'tileset');
  mkdirSync(path.join(ts, 'tiles', '0', '0'), { recursive: true });
  mkdirSync(path.join(base, 'mnt'));
  writeFileSync(path.join(base, 'secret.txt'), SECRET);
  writeFileSync(path.join(ts, 'tileset.json'), JSON.stringify({ asset: { version: '1.1' }, pad: 'x'.repeat(600) }));
  writeFileSync(path.join(ts, 'tiles', '0', '0', '0.glb'), Buffer.from('glTF\x02\x00\x00\x00' + 'g'.repeat(3000), 'latin1'));
  for (let i = 0; i < FILES; i++) writeFileSync(path.join(ts, `f${i}.txt`), `file ${i}`);
  writeFileSync(path.join(base, 'mnt', 'ok.txt'), 'ok');
  srv = await startServer({ tilesets: { t: ts }, mounts: { '/m': path.join(base, 'mnt') },
    args: ['--header-timeout-ms', '2000'] });
});
after(async () => {
  await srv?.stop();
  if (base) rmSync(base, { recursive: true, force: true });
});

// mulberry32: a small, fixed PRNG so the corpus is the same on every run.
function rng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
const rand = rng(SEED);
const pick = (xs) => xs[Math.floor(rand() * xs.length)];
const int = (lo, hi) => lo + Math.floor(rand() * (hi - lo + 1));
const hex = (b) => '%' + b.toString(16).padStart(2, '0').toUpperCase();

const request = (method, target, headers = '') =>
  Buffer.concat([Buffer.from(`${method} `, 'latin1'), Buffer.isBuffer(target) ? target : Buffer.from(target, 'latin1'),
    Buffer.from(` HTTP/1.1\r\nHost: fuzz\r\n${headers}\r\n`, 'latin1')]);
const prefixes = ['/tilesets/t/', '/m/', '/shaders/', '/styles/', '/vendor/draco3d/', '/', '/tilesets/', '/thumbnail.png/'];
const methods = ['GET', 'HEAD', 'OPTIONS', 'POST'];

// Each generator returns { bytes, end?, head? }: `end` half-closes after writing
// (for heads that never complete), `head` marks a HEAD request (no body).
const classes = {
  invalidUtf8() {
    const bad = pick([[0xff], [0xc0, 0xaf], [0xed, 0xa0, 0x80], [0xf4, 0x90, 0x80, 0x80], [0xe2, 0x82], [0x80],
      [0xfe, 0xfe], [0xc3]]);
    const method = pick(methods);
    const where = int(0, 2);
    const encoded = bad.map(hex).join('');
    let target;
    if (where === 0) target = pick(prefixes) + 'a' + encoded + 'b';
    else if (where === 1) target = Buffer.concat([Buffer.from(pick(prefixes), 'latin1'), Buffer.from(bad)]);
    else target = `/thumbnail.png?tileset=t&lon=${encoded}&lat=1&height=100`;
    return { bytes: request(method, target), head: method === 'HEAD' };
  },
  crlf() {
    const method = pick(methods);
    const inj = pick(['%0a', '%0d', '%0d%0a', '%0a%ff', '%0d%0aSet-Cookie:%20x=1', '%00', '%1b[31m', '%7f']);
    const target = pick([pick(prefixes) + 'x' + inj + 'y', '/%0a%ff', `/thumbnail.png?tileset=t${inj}&lon=1&lat=1&height=1`,
      `/healthz?x=${inj}`]);
    return { bytes: request(method, target), head: method === 'HEAD' };
  },
  traversal() {
    const dots = pick(['..', '%2e%2e', '%2E%2E', '.%2e', '%2e.', '%252e%252e', '%c0%ae%c0%ae', '..%00', '...']);
    const sep = pick(['/', '%2f', '%2F', '\\', '%5c', '%255c', '//', '/./']);
    const depth = int(1, 6);
    const tail = pick(['secret.txt', 'etc/passwd', 'tileset/../secret.txt', '']);
    const target = pick(prefixes) + Array.from({ length: depth }, () => dots).join(sep) + sep + tail;
    const method = pick(['GET', 'HEAD']);
    return { bytes: request(method, target), head: method === 'HEAD', traversal: true };
  },
  extremeParams() {
    // A valid request with at least one definite fault: no render is ever started.
    const params = { tileset: 't', lon: '24.9', lat: '60.1', height: '500', w: '64', h: '64' };
    const faults = [
      () => { params.lon = pick(['1e308', '-1e308', 'NaN', 'Infinity', '-0x10', '181', '1e-400x', '9'.repeat(400)]); },
      () => { params.lat = pick(['91', '-90.0000001', '', ' ', '1,5']); },
      () => { params.height = pick(['1e999', '-1e9', '10000001']); },
      () => { params.w = pick(['0', '-1', '99999999999', '15', '2049', '1.5', '']); },
      () => { params.h = pick(['4096', '0x40', '64 ']); },
      () => { params.w = '2048'; params.h = '2048'; },
      () => { params.pitch = pick(['-91', '90.1', 'down']); },
      () => { params.fov = pick(['0', '151', '-45']); },
      () => { params.time = pick(['2026-02-31T12:00Z', '2026-13-01T00:00Z', '2026-00-10T00:00Z', 'yesterday', '2026-06-21T25:61Z', '9'.repeat(60)]); },
      () => { params.bbox = pick(['1,2,3', '3,2,1,4', 'a,b,c,d', '1e308,0,1e308,1']); },
      () => { params.tileset = pick(['', '../../etc', 'nope', 't/../t', '%ff']); },
      () => { params.style = pick(['../../../etc/passwd', 'no-such', '']); },
      () => { params['x'.repeat(int(1, 3000))] = '1'; },
      () => { for (let i = 0; i < 60; i++) params['p' + i] = String(i); },
    ];
    pick(faults)();
    let q = Object.entries(params).map(([k, v]) => `${encodeURIComponent(k)}=${encodeURIComponent(v)}`).join('&');
    if (rand() < 0.2) q += '&lat=2'; // repeated
    return { bytes: request('GET', `/thumbnail.png?${q}`), expectClient: true };
  },
  malformed() {
    const forms = [
      () => Buffer.from(`${pick(['GARBAGE', 'GET', 'GET /', '\r\n\r\n', 'get / http/1.1', ' GET / HTTP/1.1'])}\r\n\r\n`),
      () => Buffer.from(`GET / HTTP/${pick(['9', '2.0', '1.2', '0.9', '1', '1.1.1', 'x.y'])}\r\nHost: x\r\n\r\n`),
      () => Buffer.from('GET / HTTP/1.1\r\n\r\n'), // no Host
      () => Buffer.from(`GET / HTTP/1.1\r\nHost: x\r\n${'X-Big: ' + 'v'.repeat(int(17000, 40000))}\r\n\r\n`),
      () => Buffer.from(`GET / HTTP/1.1\r\nHost: x\r\n${Array.from({ length: 150 }, (_, i) => `H${i}: v`).join('\r\n')}\r\n\r\n`),
      () => Buffer.from('GET / HTTP/1.1\r\nHost: x\r\n folded\r\n\r\n'),
      () => Buffer.from('GET / HTTP/1.1\r\nHost : x\r\n\r\n'),
      () => Buffer.from('GET / HTTP/1.1\r\nHost: x\rY: z\r\n\r\n'),
      () => Buffer.from('GET / HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\nContent-Length: 6\r\n\r\nhello'),
      () => Buffer.from('POST /healthz HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n5\r\nhello\r\n0\r\n\r\n'),
      () => Buffer.from(`POST /x HTTP/1.1\r\nHost: x\r\nContent-Length: ${int(1, 1e6)}\r\n\r\n${'b'.repeat(int(0, 2000))}`),
      () => Buffer.from(`${pick(['BREW', 'PROPFIND', 'TRACE', 'CONNECT', 'M'.repeat(40), 'DELETE', 'PATCH'])} /healthz HTTP/1.1\r\nHost: x\r\n\r\n`),
      () => Buffer.from('PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n'),
      () => Buffer.from([0x16, 0x03, 0x01, 0x02, 0x00, 0x01, 0x00, 0x01, 0xfc, 0x03, 0x03]), // TLS ClientHello start
      () => Buffer.from(Array.from({ length: int(1, 600) }, () => int(0, 255))),
      () => Buffer.from(`GET /${'a'.repeat(int(8200, 12000))} HTTP/1.1\r\nHost: x\r\n\r\n`),
      () => Buffer.from('GET / HTTP/1.1\r\nHost: x\r\nX: a\x00b\r\n\r\n'),
      () => Buffer.from('GET / HTTP/1.1\r\nHost: x\r\n'), // head never completes
      () => Buffer.from('GET * HTTP/1.1\r\nHost: x\r\n\r\n'),
      () => Buffer.from('OPTIONS * HTTP/1.1\r\nHost: x\r\n\r\n'),
      () => Buffer.from('GET http://fuzz/tilesets/t/f1.txt HTTP/1.1\r\nHost: x\r\n\r\n'),
      () => Buffer.from('GET /healthz HTTP/1.1\nHost: x\n\n'), // bare LF lines: accepted
    ];
    return { bytes: pick(forms)(), end: true };
  },
  pipelining() {
    const n = int(2, 8);
    const parts = [];
    const expected = [];
    const head = [];
    for (let i = 0; i < n; i++) {
      const kind = int(0, 4);
      if (kind <= 1) {
        const f = int(0, FILES - 1);
        const method = kind === 0 ? 'GET' : 'HEAD';
        parts.push(request(method, `/tilesets/t/f${f}.txt`));
        expected.push({ status: 200, body: method === 'GET' ? `file ${f}` : '' });
        head.push(method === 'HEAD');
      } else if (kind === 2) {
        parts.push(request('GET', '/tilesets/t/%ff'));
        expected.push({ status: 400 });
        head.push(false);
      } else if (kind === 3) {
        parts.push(request('GET', `/tilesets/t/missing${i}.glb`));
        expected.push({ status: 404 });
        head.push(false);
      } else {
        parts.push(request('OPTIONS', '/tilesets/t/f0.txt'));
        expected.push({ status: 204 });
        head.push(false);
      }
    }
    return { bytes: Buffer.concat(parts), pipelined: expected, headList: head };
  },
};

function corpus(count) {
  const names = Object.keys(classes);
  const out = [];
  for (let i = 0; i < count; i++) {
    const cls = names[i % names.length];
    out.push({ cls, ...classes[cls]() });
  }
  return out;
}

async function pool(items, width, fn) {
  let next = 0;
  await Promise.all(Array.from({ length: width }, async () => {
    while (next < items.length) await fn(items[next++]);
  }));
}

test(`fuzz: ${2100} seeded requests, no crash, no 5xx, JSON errors, nothing from outside the roots`, async () => {
  const cases = corpus(2100);
  let requests = 0;
  const failures = [];
  const seen = {};
  await pool(cases, 16, async (c) => {
    const headOnly = c.headList ?? [c.head];
    const r = await exchange(srv.port, c.bytes, {
      expect: c.pipelined ? c.pipelined.length : 1, headOnly, end: Boolean(c.end), timeoutMs: 4000,
    });
    const label = `${c.cls}: ${JSON.stringify(c.bytes.subarray(0, 120).toString('latin1'))}`;
    requests += c.pipelined ? c.pipelined.length : 1;
    if (r.error) failures.push(`${label}: unparsable response (${r.error})`);
    if (r.raw.includes(SECRET) || r.raw.includes('root:x:0:0')) failures.push(`${label}: leaked bytes from outside the roots`);
    if (r.timedOut && !c.end) failures.push(`${label}: no answer within 4 s`);
    for (const res of r.responses) {
      seen[res.status] = (seen[res.status] ?? 0) + 1;
      if (res.status >= 500) failures.push(`${label}: ${res.status} ${res.body.toString().slice(0, 200)}`);
      if (res.status >= 400 && !(c.head && res.body.length === 0)) {
        if (!/^application\/json/.test(res.headers['content-type'] ?? '')) failures.push(`${label}: non-JSON error`);
        else {
          try {
            const j = JSON.parse(res.body.toString('utf8'));
            if (typeof j.error !== 'string' || typeof j.reason !== 'string' || !j.reason) failures.push(`${label}: JSON error without a reason`);
          } catch { failures.push(`${label}: error body is not JSON`); }
        }
      }
    }
    if (c.expectClient && r.responses.length === 1 && !(r.responses[0].status === 400 || r.responses[0].status === 404))
      failures.push(`${label}: a faulty thumbnail request got ${r.responses[0].status}`);
    if (c.traversal && r.responses.some((x) => x.status === 200)) failures.push(`${label}: traversal answered 200`);
    if (c.pipelined) {
      if (r.responses.length !== c.pipelined.length) failures.push(`${label}: ${r.responses.length} of ${c.pipelined.length} pipelined answers`);
      c.pipelined.forEach((want, i) => {
        const got = r.responses[i];
        if (!got) return;
        if (got.status !== want.status) failures.push(`${label}: pipelined #${i} got ${got.status}, want ${want.status}`);
        else if (want.body !== undefined && got.body.toString() !== want.body) failures.push(`${label}: pipelined #${i} out of order`);
      });
    }
  });
  assert.ok(requests >= 2000, `${requests} requests`);
  assert.deepEqual(failures.slice(0, 20), [], `${failures.length} failures`);
  assert.ok(seen[400] > 100 && seen[200] > 100, `a spread of answers: ${JSON.stringify(seen)}`);
  assert.equal(srv.process.exitCode, null, 'the server is still running');
  assert.equal((await get(`${srv.url}/healthz`)).status, 200);
});
