// HTTP/1.1 details: pipelined requests answered in order, unknown methods 405
// with Allow at once, the JSON access log with control bytes escaped, and
// /metrics in the Prometheus text format.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { startServer } from '../support/server.mjs';
import { get, exchange } from './http-helpers.mjs';

let srv;
let dir;

before(async () => {
  dir = mkdtempSync(path.join(tmpdir(), 'merian-proto-'));
  writeFileSync(path.join(dir, 'tileset.json'), '{"asset":{"version":"1.1"}}');
  for (let i = 0; i < 5; i++) writeFileSync(path.join(dir, `f${i}.txt`), `file ${i}`);
  srv = await startServer({ tilesets: { t: dir }, args: ['--access-log'] });
});
after(async () => {
  await srv?.stop();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

const req = (method, target, extra = '') => `${method} ${target} HTTP/1.1\r\nHost: t\r\n${extra}\r\n`;

test('pipelined requests are all answered, in order, on one connection', async () => {
  const order = [3, 0, 4, 1, 2, 0];
  const bytes = order.map((i) => req('GET', `/tilesets/t/f${i}.txt`)).join('') + req('GET', '/healthz');
  const r = await exchange(srv.port, bytes, { expect: order.length + 1 });
  assert.equal(r.responses.length, order.length + 1);
  order.forEach((i, k) => assert.equal(r.responses[k].body.toString(), `file ${i}`));
  assert.equal(r.responses[order.length].status, 200);
  assert.equal(r.closed, false, 'the connection stays open');
});

test('unknown methods get 405 with Allow at once', async () => {
  for (const method of ['BREW', 'PUT', 'DELETE', 'PROPFIND']) {
    const t0 = performance.now();
    const r = await exchange(srv.port, req(method, '/healthz'), { expect: 1 });
    const ms = performance.now() - t0;
    assert.equal(r.responses[0].status, 405, method);
    assert.equal(r.responses[0].headers.allow, 'GET, HEAD, OPTIONS');
    assert.match(JSON.parse(r.responses[0].body).reason, new RegExp(method));
    assert.ok(ms < 500, `${method} answered in ${ms.toFixed(0)} ms`);
  }
  // A body that is not read: answered, then the connection is closed cleanly.
  const post = await exchange(srv.port, 'POST /healthz HTTP/1.1\r\nHost: t\r\nContent-Length: 11\r\n\r\nhello world');
  assert.equal(post.responses[0].status, 405);
  assert.equal(post.closed, true);
});

test('the access log is JSON lines, control bytes escaped', async () => {
  const target = '/tilesets/t/x\x1b[31m\xffend';
  await exchange(srv.port, Buffer.from(`GET ${target} HTTP/1.1\r\nHost: t\r\n\r\n`, 'latin1'), { end: true });
  await exchange(srv.port, req('GET', '/tilesets/t/%0a%ff'), { expect: 1 });
  await get(`${srv.url}/tilesets/t/f1.txt`);
  const lines = srv.stderr().split('\n').filter((l) => l.startsWith('{'));
  const entries = lines.map((l) => JSON.parse(l));
  assert.ok(entries.length >= 3);
  for (const e of entries) {
    for (const k of ['time', 'remote', 'method', 'target', 'status', 'route', 'bytes', 'ms']) assert.ok(k in e, k);
  }
  assert.ok(!srv.stderr().includes('\x1b'), 'no raw ESC in the log');
  const raw = entries.find((e) => e.target.startsWith('/tilesets/t/x'));
  assert.equal(raw.status, 400);
  assert.equal(raw.target, '/tilesets/t/x\x1b[31m\\xffend', 'ESC JSON-escaped, the invalid byte as \\xff');
  const ok = entries.find((e) => e.target === '/tilesets/t/f1.txt');
  assert.equal(ok.status, 200);
  assert.equal(ok.route, 'tileset');
  assert.equal(ok.bytes, 6);
});

test('/metrics is Prometheus text: requests by route and status, histograms, queue and caches', async () => {
  for (let i = 0; i < 5; i++) await get(`${srv.url}/tilesets/t/f${i}.txt`);
  await get(`${srv.url}/tilesets/t/nope.glb`);
  const r = await get(`${srv.url}/metrics`);
  assert.equal(r.status, 200);
  assert.match(r.headers['content-type'], /^text\/plain; version=0\.0\.4/);
  const text = r.body.toString();
  const typed = new Map();
  const samples = [];
  for (const line of text.split('\n')) {
    if (line === '') continue;
    let m;
    if ((m = /^# HELP ([a-zA-Z_:][a-zA-Z0-9_:]*) .+$/.exec(line))) continue;
    if ((m = /^# TYPE ([a-zA-Z_:][a-zA-Z0-9_:]*) (counter|gauge|histogram)$/.exec(line))) {
      typed.set(m[1], m[2]);
      continue;
    }
    m = /^([a-zA-Z_:][a-zA-Z0-9_:]*)(\{([a-z_]+="[^"\\\n]*"(,[a-z_]+="[^"\\\n]*")*)\})? (\S+)$/.exec(line);
    assert.ok(m, `a sample line: ${line}`);
    assert.ok(!Number.isNaN(Number(m[5])), line);
    const family = m[1].replace(/_(bucket|sum|count)$/, '');
    assert.ok(typed.has(m[1]) || typed.get(family) === 'histogram', `TYPE before ${m[1]}`);
    samples.push({ name: m[1], labels: Object.fromEntries([...(m[3] ?? '').matchAll(/([a-z_]+)="([^"]*)"/g)].map((x) => [x[1], x[2]])), value: Number(m[5]) });
  }
  const find = (name, labels = {}) => samples.filter((s) => s.name === name && Object.entries(labels).every(([k, v]) => s.labels[k] === v));
  assert.ok(find('merian_http_requests_total', { route: 'tileset', status: '200' })[0]?.value >= 5);
  assert.ok(find('merian_http_requests_total', { route: 'tileset', status: '404' })[0]?.value >= 1);
  const buckets = find('merian_http_request_duration_seconds_bucket', { route: 'tileset' });
  assert.ok(buckets.length > 5);
  for (let i = 1; i < buckets.length; i++) assert.ok(buckets[i].value >= buckets[i - 1].value, 'cumulative buckets');
  assert.equal(buckets.at(-1).labels.le, '+Inf');
  assert.equal(buckets.at(-1).value, find('merian_http_request_duration_seconds_count', { route: 'tileset' })[0].value);
  for (const name of ['merian_render_queue_depth', 'merian_render_running', 'merian_thumbnail_cache_hits_total',
    'merian_gzip_cache_hits_total', 'merian_http_connections', 'merian_uptime_seconds'])
    assert.equal(find(name).length, 1, name);
  assert.equal(typed.get('merian_render_queue_depth'), 'gauge');
  assert.equal(typed.get('merian_thumbnail_cache_hits_total'), 'counter');
});
