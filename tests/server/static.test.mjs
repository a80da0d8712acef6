// merian-server static files: MIME types, ETag/304, Cache-Control, CORS, gzip.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, mkdirSync, writeFileSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { gunzipSync } from 'node:zlib';
import { startServer } from '../support/server.mjs';
import { repoRoot } from '../support/paths.mjs';
import { get, getJson } from './http-helpers.mjs';

let srv;
let dir;
const bigJson = JSON.stringify({ buildings: Array.from({ length: 400 }, (_, i) => ({ id: i, height: i % 37 })) });
const files = {
  'tileset.json': bigJson,
  'tiles/0/0/0.glb': Buffer.from('glTF\x02\x00\x00\x00' + 'x'.repeat(2000), 'latin1'),
  'app.js': 'export const answer = 42;\n'.repeat(40),
  'mod.mjs': 'export {};\n',
  'decoder.wasm': Buffer.from([0, 0x61, 0x73, 0x6d, 1, 0, 0, 0]),
  'pic.png': Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
  'page.html': '<!doctype html><title>x</title>\n'.repeat(20),
  'style.css': 'body { margin: 0 }\n'.repeat(30),
  'icon.svg': '<svg xmlns="http://www.w3.org/2000/svg"></svg>\n'.repeat(10),
  'tiny.json': '{}',
};
const expectedType = {
  'tileset.json': /^application\/json/,
  'tiles/0/0/0.glb': /^model\/gltf-binary$/,
  'app.js': /^text\/javascript/,
  'mod.mjs': /^text\/javascript/,
  'decoder.wasm': /^application\/wasm$/,
  'pic.png': /^image\/png$/,
  'page.html': /^text\/html/,
  'style.css': /^text\/css/,
  'icon.svg': /^image\/svg\+xml$/,
};

before(async () => {
  dir = mkdtempSync(path.join(tmpdir(), 'merian-static-'));
  for (const [name, body] of Object.entries(files)) {
    mkdirSync(path.dirname(path.join(dir, name)), { recursive: true });
    writeFileSync(path.join(dir, name), body);
  }
  srv = await startServer({ tilesets: { fx: dir }, mounts: { '/mnt/fx': dir } });
});
after(async () => {
  await srv?.stop();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

test('MIME types by extension, bytes as on disk', async () => {
  for (const [name, re] of Object.entries(expectedType)) {
    const r = await get(`${srv.url}/tilesets/fx/${name}`);
    assert.equal(r.status, 200, name);
    assert.match(r.headers['content-type'], re, name);
    assert.deepEqual(r.body, readFileSync(path.join(dir, name)), name);
  }
});

test('ETag and If-None-Match give 304, a changed file a new ETag', async () => {
  const url = `${srv.url}/tilesets/fx/tiles/0/0/0.glb`;
  const first = await get(url);
  const etag = first.headers.etag;
  assert.match(etag, /^"[^"]+"$/, 'strong ETag');
  const again = await get(url, { 'If-None-Match': etag });
  assert.equal(again.status, 304);
  assert.equal(again.body.length, 0);
  assert.equal(again.headers.etag, etag);
  const listed = await get(url, { 'If-None-Match': `"nope", ${etag}` });
  assert.equal(listed.status, 304);
  const other = await get(url, { 'If-None-Match': '"something-else"' });
  assert.equal(other.status, 200);
  writeFileSync(path.join(dir, 'tiles/0/0/0.glb'), Buffer.from('glTF\x02\x00\x00\x00' + 'y'.repeat(2100), 'latin1'));
  const changed = await get(url, { 'If-None-Match': etag });
  assert.equal(changed.status, 200);
  assert.notEqual(changed.headers.etag, etag);
});

test('Cache-Control: tiles long, tileset.json/client/shaders/styles revalidated', async () => {
  assert.equal((await get(`${srv.url}/tilesets/fx/tiles/0/0/0.glb`)).headers['cache-control'], 'public, max-age=3600');
  assert.equal((await get(`${srv.url}/tilesets/fx/tileset.json`)).headers['cache-control'], 'no-cache');
  const styles = await getJson(`${srv.url}/styles/`);
  assert.ok(styles.json.styles.length > 0, 'the repository has styles');
  const style = await get(`${srv.url}/styles/${styles.json.styles[0]}.json`);
  assert.equal(style.status, 200);
  assert.equal(style.headers['cache-control'], 'no-cache');
  assert.match(style.headers['content-type'], /^application\/json/);
  if (existsSync(path.join(repoRoot, 'client', 'index.html'))) {
    const index = await get(`${srv.url}/`);
    assert.equal(index.status, 200);
    assert.match(index.headers['content-type'], /^text\/html/);
    assert.equal(index.headers['cache-control'], 'no-cache');
  }
  if (existsSync(path.join(repoRoot, 'shaders', 'passes.json'))) {
    const passes = await get(`${srv.url}/shaders/passes.json`);
    assert.equal(passes.status, 200);
    assert.equal(passes.headers['cache-control'], 'no-cache');
  }
});

test('draco3d decoder is served from node_modules as application/wasm', async (t) => {
  const wasm = path.join(repoRoot, 'node_modules', 'draco3d', 'draco_decoder.wasm');
  if (!existsSync(wasm)) return t.skip('node_modules/draco3d not installed');
  const r = await get(`${srv.url}/vendor/draco3d/draco_decoder.wasm`);
  assert.equal(r.status, 200);
  assert.equal(r.headers['content-type'], 'application/wasm');
  assert.deepEqual(r.body, readFileSync(wasm));
});

test('CORS on every response and OPTIONS preflight', async () => {
  for (const p of ['/tilesets/fx/tileset.json', '/healthz', '/tilesets/fx/missing.glb', '/thumbnail.png']) {
    const r = await get(`${srv.url}${p}`);
    assert.equal(r.headers['access-control-allow-origin'], '*', p);
  }
  const pre = await get(`${srv.url}/tilesets/fx/tileset.json`, {
    Origin: 'http://example.test',
    'Access-Control-Request-Method': 'GET',
    'Access-Control-Request-Headers': 'if-none-match',
  }, 'OPTIONS');
  assert.equal(pre.status, 204);
  assert.equal(pre.headers['access-control-allow-origin'], '*');
  assert.match(pre.headers['access-control-allow-methods'], /GET/);
  assert.match(pre.headers['access-control-allow-headers'], /if-none-match/i);
});

test('gzip for text when accepted, never for .glb, q=0 honoured', async () => {
  const url = `${srv.url}/tilesets/fx/tileset.json`;
  const plain = await get(url);
  assert.equal(plain.headers['content-encoding'], undefined);
  assert.equal(plain.body.toString(), bigJson);
  const gz = await get(url, { 'Accept-Encoding': 'br, gzip;q=0.5' });
  assert.equal(gz.headers['content-encoding'], 'gzip');
  assert.match(gz.headers.vary, /Accept-Encoding/i);
  assert.ok(gz.body.length < bigJson.length / 3, `compressed ${gz.body.length} < ${bigJson.length}/3`);
  assert.equal(gunzipSync(gz.body).toString(), bigJson);
  assert.notEqual(gz.headers.etag, plain.headers.etag, 'each representation has its own ETag');
  assert.equal((await get(url, { 'Accept-Encoding': 'gzip', 'If-None-Match': gz.headers.etag })).status, 304);
  assert.equal((await get(url, { 'Accept-Encoding': 'gzip;q=0' })).headers['content-encoding'], undefined);
  assert.equal((await get(url, { 'Accept-Encoding': 'br' })).headers['content-encoding'], undefined);
  const js = await get(`${srv.url}/tilesets/fx/app.js`, { 'Accept-Encoding': 'gzip' });
  assert.equal(js.headers['content-encoding'], 'gzip');
  assert.equal(gunzipSync(js.body).toString(), files['app.js']);
  const glb = await get(`${srv.url}/tilesets/fx/tiles/0/0/0.glb`, { 'Accept-Encoding': 'gzip, br' });
  assert.equal(glb.headers['content-encoding'], undefined);
  assert.deepEqual(glb.body, readFileSync(path.join(dir, 'tiles/0/0/0.glb')));
});

test('mounts serve their directory; the tileset list and healthz are JSON', async () => {
  const r = await get(`${srv.url}/mnt/fx/app.js`);
  assert.equal(r.status, 200);
  assert.equal(r.body.toString(), files['app.js']);
  const list = await getJson(`${srv.url}/tilesets/`);
  assert.deepEqual(list.json.tilesets, ['fx']);
  const h = await getJson(`${srv.url}/healthz`);
  assert.equal(h.status, 200);
  assert.equal(h.json.status, 'ok');
  assert.deepEqual(h.json.tilesets, ['fx']);
  assert.equal(typeof h.json.thumbnails, 'boolean');
});

test('errors are JSON with a reason, and the server keeps serving', async () => {
  for (const [p, status] of [['/tilesets/nope/tileset.json', 404], ['/tilesets/fx/missing.glb', 404],
    ['/tilesets/fx', 404], ['/no/such/file.js', 404]]) {
    const r = await getJson(`${srv.url}${p}`);
    assert.equal(r.status, status, p);
    assert.match(r.headers['content-type'], /^application\/json/);
    assert.equal(typeof r.json.error, 'string');
    assert.ok(r.json.reason.length > 0, p);
  }
  const post = await get(`${srv.url}/healthz`, {}, 'POST');
  assert.equal(post.status, 405);
  assert.equal((await get(`${srv.url}/healthz`)).status, 200);
});

test('HEAD gives headers without a body', async () => {
  const r = await get(`${srv.url}/tilesets/fx/tiles/0/0/0.glb`, {}, 'HEAD');
  assert.equal(r.status, 200);
  assert.equal(r.body.length, 0);
  assert.equal(r.headers['content-type'], 'model/gltf-binary');
});
