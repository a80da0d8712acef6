// Shared pieces of the load benchmarks: Debian's wrk and nginx (installed here on
// first use, never by setup.sh), a wrk run over a list of paths with its figures
// parsed, a free loopback port, the .glb files of a tileset, a process's RSS.
import { spawn, spawnSync } from 'node:child_process';
import { readdirSync, readFileSync, writeFileSync } from 'node:fs';
import net from 'node:net';
import path from 'node:path';

export function ensureTools(tools = { wrk: 'wrk', nginx: 'nginx-light' }) {
  const missing = Object.entries(tools).filter(([bin]) => spawnSync('sh', ['-c', `command -v ${bin} || test -x /usr/sbin/${bin}`]).status !== 0);
  if (!missing.length) return;
  const pkgs = missing.map(([, pkg]) => pkg);
  console.log(`bench: installing ${pkgs.join(' ')} (apt-get)`);
  const root = process.getuid?.() === 0;
  const cmd = root ? 'apt-get' : 'sudo';
  const args = root ? ['install', '-y', ...pkgs] : ['apt-get', 'install', '-y', ...pkgs];
  const r = spawnSync(cmd, args, { stdio: 'inherit', env: { ...process.env, DEBIAN_FRONTEND: 'noninteractive' } });
  if (r.status !== 0) throw new Error(`apt-get install ${pkgs.join(' ')} failed`);
}

export function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
    s.on('error', reject);
  });
}

export function glbFiles(dir, rel = '') {
  const out = [];
  for (const e of readdirSync(path.join(dir, rel), { withFileTypes: true })) {
    const r = path.posix.join(rel, e.name);
    if (e.isDirectory()) out.push(...glbFiles(dir, r));
    else if (e.name.endsWith('.glb')) out.push(r);
  }
  return out.sort();
}

// CPU time (user + system, seconds) of processes and all their threads, from /proc.
export function cpuSeconds(pids) {
  let ticks = 0;
  for (const pid of pids) {
    for (const task of readdirSync(`/proc/${pid}/task`)) {
      const stat = readFileSync(`/proc/${pid}/task/${task}/stat`, 'utf8');
      const f = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      ticks += Number(f[11]) + Number(f[12]);
    }
  }
  return ticks / 100; // USER_HZ
}

export function childPids(pid) {
  try {
    return readFileSync(`/proc/${pid}/task/${pid}/children`, 'utf8').trim().split(/\s+/).filter(Boolean).map(Number);
  } catch {
    return [];
  }
}

export function rssKiB(pid) {
  const m = /VmRSS:\s+(\d+) kB/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'));
  return m ? Number(m[1]) : NaN;
}

const UNIT = { us: 1e-3, ms: 1, s: 1e3, m: 6e4 };
const ms = (text) => {
  const m = /^([\d.]+)(us|ms|s|m)$/.exec(text);
  return m ? Number(m[1]) * UNIT[m[2]] : NaN;
};

// Runs wrk against base + each path in turn (a Lua request hook); resolves the figures.
export function runWrk({ base, paths, connections, seconds, threads = 2, headers = {}, scriptDir }) {
  const script = path.join(scriptDir, `wrk-${process.pid}.lua`);
  const lua = [
    `local paths = {${paths.map((p) => JSON.stringify(p)).join(', ')}}`,
    ...Object.entries(headers).map(([k, v]) => `wrk.headers[${JSON.stringify(k)}] = ${JSON.stringify(v)}`),
    'local i = 0',
    'request = function()',
    '  i = i % #paths + 1',
    '  return wrk.format("GET", paths[i])',
    'end',
  ].join('\n');
  writeFileSync(script, lua + '\n');
  return new Promise((resolve, reject) => {
    const child = spawn('wrk', ['-t', String(Math.min(threads, connections)), '-c', String(connections),
      '-d', `${seconds}s`, '--timeout', '2s', '--latency', '-s', script, base], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    child.stdout.on('data', (d) => { out += d; });
    child.stderr.on('data', (d) => { out += d; });
    child.on('error', reject);
    child.on('exit', (code) => {
      if (code !== 0) return reject(new Error(`wrk exited ${code}: ${out}`));
      const num = (re) => Number(re.exec(out)?.[1] ?? 0);
      const sock = /Socket errors: connect (\d+), read (\d+), write (\d+), timeout (\d+)/.exec(out);
      resolve({
        requests_per_second: num(/Requests\/sec:\s+([\d.]+)/),
        requests: num(/(\d+) requests in/),
        p50_ms: ms(/\s50%\s+(\S+)/.exec(out)?.[1] ?? ''),
        p99_ms: ms(/\s99%\s+(\S+)/.exec(out)?.[1] ?? ''),
        errors: {
          connect: sock ? Number(sock[1]) : 0, read: sock ? Number(sock[2]) : 0,
          write: sock ? Number(sock[3]) : 0, timeout: sock ? Number(sock[4]) : 0,
          non_2xx_3xx: num(/Non-2xx or 3xx responses: (\d+)/),
        },
      });
    });
  });
}

export const totalErrors = (e) => e.connect + e.read + e.write + e.timeout + e.non_2xx_3xx;

export { median } from './support.mjs';

// nginx serving `dir` at /tilesets/NAME/ on loopback: the same files, sendfile on,
// no access log (merian-server logs nothing by default either).
export async function startNginx({ dir, name, workDir }) {
  const port = await freePort();
  const conf = path.join(workDir, 'nginx.conf');
  writeFileSync(conf, `daemon off;
worker_processes auto;
pid ${workDir}/nginx.pid;
error_log ${workDir}/error.log;
events { worker_connections 4096; }
http {
  access_log off;
  sendfile on;
  tcp_nopush on;
  keepalive_requests 1000000;
  keepalive_timeout 60s;
  gzip on;
  gzip_types application/json;
  types { model/gltf-binary glb; application/json json; }
  client_body_temp_path ${workDir}/body;
  proxy_temp_path ${workDir}/proxy;
  fastcgi_temp_path ${workDir}/fastcgi;
  uwsgi_temp_path ${workDir}/uwsgi;
  scgi_temp_path ${workDir}/scgi;
  server {
    listen 127.0.0.1:${port};
    location /tilesets/${name}/ { alias ${dir}/; }
  }
}
`);
  const bin = spawnSync('sh', ['-c', 'command -v nginx || echo /usr/sbin/nginx'], { encoding: 'utf8' }).stdout.trim();
  const child = spawn(bin, ['-c', conf, '-p', workDir], { stdio: ['ignore', 'ignore', 'pipe'] });
  let err = '';
  child.stderr.on('data', (d) => { err += d; });
  const url = `http://127.0.0.1:${port}`;
  for (let i = 0; i < 100; i++) {
    try {
      const r = await fetch(`${url}/tilesets/${name}/tileset.json`);
      if (r.ok) break;
    } catch { /* not yet */ }
    if (child.exitCode !== null) throw new Error(`nginx exited: ${err}`);
    await new Promise((r) => setTimeout(r, 50));
  }
  return {
    url,
    pids: () => [child.pid, ...childPids(child.pid)],
    stop: () => new Promise((resolve) => {
      if (child.exitCode !== null) return resolve();
      child.once('exit', resolve);
      child.kill('SIGTERM');
    }),
  };
}
