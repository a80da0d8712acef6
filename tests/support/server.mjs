// Starts the built merian-server on an ephemeral loopback port for a test.
//   const srv = await startServer({tilesets: {helsinki: dir}, mounts: {'/cesium': dir}});
//   await fetch(`${srv.url}/healthz`); ... await srv.stop();
// The server prints `merian-server listening on http://HOST:PORT` once it accepts
// connections; we wait for that line instead of polling.
import { spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import { repoRoot, serverBin } from './paths.mjs';

const live = new Set();
process.on('exit', () => {
  for (const c of live) {
    try { c.kill('SIGKILL'); } catch { /* already gone */ }
  }
});

const LISTEN_RE = /^merian-server listening on (http:\/\/[^\s:]+:(\d+))\s*$/m;

export async function startServer({ tilesets = {}, mounts = {}, args = [], env = {}, timeoutMs = 20000 } = {}) {
  if (!existsSync(serverBin)) {
    throw new Error(`merian-server not built: ${serverBin} (set MERIAN_BUILD_DIR or MERIAN_SERVER_BIN)`);
  }
  const argv = ['--host', '127.0.0.1', '--port', '0', '--root', repoRoot];
  for (const [name, dir] of Object.entries(tilesets)) argv.push('--tileset', `${name}=${dir}`);
  for (const [prefix, dir] of Object.entries(mounts)) argv.push('--mount', `${prefix}=${dir}`);
  argv.push(...args);

  const child = spawn(serverBin, argv, {
    cwd: repoRoot,
    env: { ...process.env, ...env },
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let stdout = '';
  let stderr = '';
  child.stderr.setEncoding('utf8');
  child.stderr.on('data', (d) => { stderr += d; if (stderr.length > 65536) stderr = stderr.slice(-32768); });
  child.stdout.setEncoding('utf8');

  const exited = new Promise((resolve) => child.once('exit', (code, signal) => resolve({ code, signal })));

  const { url, port } = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      child.kill('SIGKILL');
      reject(new Error(`merian-server did not report listening within ${timeoutMs} ms\n${stderr}`));
    }, timeoutMs);
    const onData = (d) => {
      stdout += d;
      const m = LISTEN_RE.exec(stdout);
      if (m) {
        clearTimeout(timer);
        child.stdout.off('data', onData);
        child.stdout.resume(); // keep draining so the child never blocks on a full pipe
        resolve({ url: m[1], port: Number(m[2]) });
      }
    };
    child.stdout.on('data', onData);
    exited.then(({ code, signal }) => {
      clearTimeout(timer);
      reject(new Error(`merian-server exited (code ${code}, signal ${signal}) before listening\n${stderr}`));
    });
  });

  // A test that forgets stop() must not hang its process or leave a server behind:
  // the child does not hold the event loop open, and is killed when node exits.
  live.add(child);
  exited.then(() => live.delete(child));
  child.unref();
  child.stdout.unref?.();
  child.stderr.unref?.();

  let stopping = null;
  async function stop() {
    if (!stopping) {
      stopping = (async () => {
        if (child.exitCode === null && child.signalCode === null) {
          child.kill('SIGTERM');
          const t = setTimeout(() => child.kill('SIGKILL'), 5000);
          await exited;
          clearTimeout(t);
        }
      })();
    }
    return stopping;
  }
  return { url, port, stop, process: child, stderr: () => stderr };
}
