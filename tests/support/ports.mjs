// A loopback TCP port the OS just handed out, found synchronously (for tests that
// start a server process of their own: PostgreSQL, Slurm). Another process may
// take it before the server binds, so callers retry on a fresh one.
import { spawnSync } from 'node:child_process';

export function freePortSync() {
  const r = spawnSync(process.execPath, ['-e',
    "const s=require('net').createServer();s.listen(0,'127.0.0.1',()=>{process.stdout.write(String(s.address().port));s.close();})"],
  { encoding: 'utf8' });
  const port = Number(r.stdout);
  if (!(port > 0)) throw new Error(`no free port: ${r.stderr}`);
  return port;
}
