// merian-server as a process: --help, named exit codes, the listening line, SIGTERM.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { serverBin, repoRoot } from '../support/paths.mjs';
import { startServer } from '../support/server.mjs';

const run = (args) => spawnSync(serverBin, args, { encoding: 'utf8', timeout: 15000 });

test('--help prints every option from the table and exits 0', () => {
  const r = run(['--help']);
  assert.equal(r.status, 0);
  for (const opt of ['--host', '--port', '--tileset', '--mount', '--client-dir', '--shaders-dir', '--styles-dir',
    '--draco-dir', '--threads', '--root']) {
    assert.ok(r.stdout.includes(opt), opt);
  }
});

test('named exit codes: arguments 101, config 102, directories 103, listen 104', async () => {
  const bad = run(['--bogus']);
  assert.equal(bad.status, 101);
  assert.match(bad.stderr, /--bogus/);
  assert.equal(run(['--port', 'eighty']).status, 101);

  const tmp = mkdtempSync(path.join(tmpdir(), 'merian-life-'));
  try {
    const cfg = path.join(tmp, 'server.json');
    writeFileSync(cfg, '{"port": 1, "no_such_key": true}');
    const c = run(['--config', cfg, '--port', '0']);
    assert.equal(c.status, 102);
    assert.match(c.stderr, /no_such_key/);

    const d = run(['--port', '0', '--tileset', `gone=${path.join(tmp, 'missing')}`]);
    assert.equal(d.status, 103);
    assert.match(d.stderr, /gone/);
  } finally {
    rmSync(tmp, { recursive: true, force: true });
  }

  const a = await startServer();
  try {
    const b = run(['--host', '127.0.0.1', '--port', String(a.port), '--root', repoRoot]);
    assert.equal(b.status, 104);
    assert.match(b.stderr, /cannot listen/);
  } finally {
    await a.stop();
  }
});

test('prints the listening line once and exits 0 on SIGTERM', async () => {
  const child = spawn(serverBin, ['--host', '127.0.0.1', '--port', '0', '--root', repoRoot],
    { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  child.stdout.setEncoding('utf8');
  await new Promise((resolve, reject) => {
    const t = setTimeout(() => reject(new Error('no listening line')), 15000);
    child.stdout.on('data', (d) => {
      out += d;
      if (out.includes('\n')) { clearTimeout(t); resolve(); }
    });
  });
  assert.match(out, /^merian-server listening on http:\/\/127\.0\.0\.1:\d+\n$/);
  const port = Number(out.match(/:(\d+)\n/)[1]);
  assert.ok(port > 0);
  const h = await fetch(`http://127.0.0.1:${port}/healthz`);
  assert.equal(h.status, 200);
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  child.kill('SIGTERM');
  const { code } = await exited;
  assert.equal(code, 0);
  assert.equal(out.split('\n').filter(Boolean).length, 1, 'exactly one stdout line');
});
