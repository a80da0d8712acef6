// Path traversal in every form we know must never leave a served root. Request
// targets are sent verbatim over node:net: fetch() would normalise most of them.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, mkdirSync, writeFileSync, symlinkSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { startServer } from '../support/server.mjs';
import { rawRequest, get } from './http-helpers.mjs';

const SECRET = 'merian-secret-' + process.pid;
let srv;
let base;

before(async () => {
  // base/secret.txt sits beside the served roots; base/tileset/out.txt links to it.
  base = mkdtempSync(path.join(tmpdir(), 'merian-trav-'));
  const ts = path.join(base, 'tileset');
  const mnt = path.join(base, 'mnt');
  mkdirSync(path.join(ts, 'tiles'), { recursive: true });
  mkdirSync(mnt);
  mkdirSync(path.join(base, 'tileset-evil'));
  writeFileSync(path.join(base, 'secret.txt'), SECRET);
  writeFileSync(path.join(base, 'tileset-evil', 'x.txt'), SECRET);
  writeFileSync(path.join(ts, 'tileset.json'), '{"asset":{"version":"1.1"}}');
  writeFileSync(path.join(mnt, 'ok.txt'), 'ok');
  symlinkSync(path.join(base, 'secret.txt'), path.join(ts, 'out.txt'));
  symlinkSync(base, path.join(ts, 'tiles', 'up'));
  symlinkSync('/etc', path.join(ts, 'etc'));
  symlinkSync(path.join(ts, 'tileset.json'), path.join(ts, 'inside.json'));
  srv = await startServer({ tilesets: { t: ts }, mounts: { '/m': mnt } });
});
after(async () => {
  await srv?.stop();
  if (base) rmSync(base, { recursive: true, force: true });
});

const attempts = [
  '/tilesets/t/../secret.txt',
  '/tilesets/t/../../../../etc/passwd',
  '/tilesets/t/tiles/../../secret.txt',
  '/tilesets/t/%2e%2e/secret.txt',
  '/tilesets/t/%2E%2E/%2E%2E/etc/passwd',
  '/tilesets/t/.%2e/secret.txt',
  '/tilesets/t/..%2fsecret.txt',
  '/tilesets/t/..%2Fsecret.txt',
  '/tilesets/t/%2e%2e%2fsecret.txt',
  '/tilesets/t/..\\secret.txt',
  '/tilesets/t/..%5csecret.txt',
  '/tilesets/t/..%5Csecret.txt',
  '/tilesets/t/tileset.json%00/../../secret.txt',
  '/tilesets/t/%00',
  '/tilesets/t//etc/passwd',
  '/tilesets/t/out.txt',
  '/tilesets/t/tiles/up/secret.txt',
  '/tilesets/t/tiles/up/tileset-evil/x.txt',
  '/tilesets/t/etc/passwd',
  '/tilesets/t/./out.txt',
  '/tilesets/..%2f..%2fsecret.txt',
  '/tilesets/../../secret.txt',
  '/m/../secret.txt',
  '/m/%2e%2e/secret.txt',
  '/m/../tileset/out.txt',
  '/../../../../etc/passwd',
  '/%2e%2e/%2e%2e/%2e%2e/etc/passwd',
  '/shaders/../../../etc/passwd',
  '/styles/..%2f..%2f..%2fetc/passwd',
  '/vendor/draco3d/../../../etc/passwd',
  '//etc/passwd',
  '../../etc/passwd',
  'etc/passwd',
  '/tilesets/t/%252e%252e/secret.txt',
  '/tilesets/t/' + path.join(base, 'secret.txt'),
];

test('no traversal attempt reads outside the roots', async () => {
  for (const target of attempts) {
    const r = await rawRequest(srv.port, target);
    assert.ok(r.status === 400 || r.status === 404, `${target} → ${r.status}`);
    assert.ok(!r.body.includes(SECRET), `${target} leaked the secret`);
    assert.ok(!r.body.includes('root:x:0:0'), `${target} leaked /etc/passwd`);
    assert.match(r.headers['content-type'] ?? '', /^application\/json/, target);
    const j = JSON.parse(r.body);
    assert.ok(j.error && j.reason, `${target}: JSON error with reason`);
  }
});

test('symlinks out of the root are refused with a reason; inside ones are served', async () => {
  const out = await rawRequest(srv.port, '/tilesets/t/out.txt');
  assert.equal(out.status, 404);
  assert.match(JSON.parse(out.body).reason, /outside the served root/);
  const inside = await get(`${srv.url}/tilesets/t/inside.json`);
  assert.equal(inside.status, 200);
  assert.equal(inside.body.toString(), '{"asset":{"version":"1.1"}}');
});

test('the server still serves after every attempt', async () => {
  const h = await get(`${srv.url}/healthz`);
  assert.equal(h.status, 200);
  assert.equal((await get(`${srv.url}/tilesets/t/tileset.json`)).status, 200);
  assert.equal((await get(`${srv.url}/m/ok.txt`)).body.toString(), 'ok');
});

test('malformed request lines are answered and do not stop the server', async () => {
  for (const line of ['GARBAGE', 'GET', 'GET /healthz HTTP/9', `GET /${'a'.repeat(20000)}`]) {
    await new Promise((resolve) => {
      import('node:net').then(({ default: net }) => {
        const s = net.connect(srv.port, '127.0.0.1', () => s.end(`${line}\r\n\r\n`));
        s.on('data', () => {});
        s.on('error', resolve);
        s.on('close', resolve);
        s.setTimeout(5000, () => s.destroy());
      });
    });
  }
  assert.equal((await get(`${srv.url}/healthz`)).status, 200);
});
