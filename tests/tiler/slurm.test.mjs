// scripts/slurm/submit.sh on a real Slurm: the test starts a single-node
// cluster of its own (munged with its own key, slurmctld and slurmd on
// loopback ports the OS handed out, every state and log file in a temp dir),
// submits a 4-shard run of Helsinki (the shards as a job array, the merge as
// a job that depends on them), waits for the merge job and checks that the
// merged tileset has one run's buildings (ids and count) and leaf tiles; then
// submits the same run again after one shard's output was lost, which keeps
// the finished shards (--resume) and gives the same merge. It
// skips only where slurm-wlm is not installed and MERIAN_REQUIRE_SLURM is
// unset (.ci/run sets it; scripts/setup.sh installs slurm-wlm and munge).
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { chmodSync, existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { randomBytes } from 'node:crypto';
import os from 'node:os';
import path from 'node:path';
import { repoRoot, tilerBin } from '../support/paths.mjs';
import { leafBuildings, leafUris, report, tileOk } from './shards.mjs';
import { freePortSync } from '../support/ports.mjs';

const exe = (p) => existsSync(p) ? p : null;
const bins = { munged: exe('/usr/sbin/munged'), slurmctld: exe('/usr/sbin/slurmctld'), slurmd: exe('/usr/sbin/slurmd'), sbatch: exe('/usr/bin/sbatch') };
const why = !existsSync(tilerBin) ? `no ${tilerBin}`
  : Object.values(bins).includes(null) ? 'slurm-wlm and munge are not installed (scripts/setup.sh installs them)'
    : process.getuid?.() !== 0 ? 'not root: slurmd must run as root to start jobs as any user' : false;
if (why && process.env.MERIAN_REQUIRE_SLURM) throw new Error(`slurm test: ${why}`);

const helsinki = path.join(repoRoot, 'data/osm/Helsinki.osm.pbf');
let dir;
const pids = [];

function run(cmd, args, env = {}) {
  const r = spawnSync(cmd, args, { encoding: 'utf8', env: { ...process.env, ...env } });
  if (r.status !== 0) throw new Error(`${cmd} ${args.join(' ')}: ${r.stderr || r.stdout}`);
  return r.stdout;
}
const tail = (f) => (existsSync(f) ? readFileSync(f, 'utf8').slice(-3000) : '(no log)');
function logs() {
  const out = [];
  for (const f of ['munged.log', 'slurmctld.log', 'slurmd.log']) out.push(`--- ${f} ---\n${tail(path.join(dir, f))}`);
  const jobLogs = path.join(dir, 'work', 'logs');
  if (existsSync(jobLogs)) for (const f of readdirSync(jobLogs)) out.push(`--- job log ${f} ---\n${tail(path.join(jobLogs, f))}`);
  return out.join('\n');
}
const sleep = (ms) => Atomics.wait(new Int32Array(new SharedArrayBuffer(4)), 0, 0, ms);

function startCluster() {
  dir = mkdtempSync(path.join(os.tmpdir(), 'merian-slurm-'));
  // munged wants its socket's directory searchable by all and its key private
  chmodSync(dir, 0o711);
  const key = path.join(dir, 'munge.key');
  writeFileSync(key, randomBytes(1024), { mode: 0o400 });
  const sock = path.join(dir, 'munge.sock');
  run(bins.munged, [`--key-file=${key}`, `--socket=${sock}`, `--pid-file=${dir}/munged.pid`, `--log-file=${dir}/munged.log`, `--seed-file=${dir}/munged.seed`]);
  pids.push(path.join(dir, 'munged.pid'));
  for (const d of ['state', 'spool']) mkdirSync(path.join(dir, d));
  const host = os.hostname().split('.')[0];
  const conf = path.join(dir, 'slurm.conf');
  writeFileSync(conf, [
    'ClusterName=merian-test', `SlurmctldHost=${host}(127.0.0.1)`, `SlurmctldPort=${freePortSync()}`, `SlurmdPort=${freePortSync()}`,
    'AuthType=auth/munge', `AuthInfo=socket=${sock}`, 'CredType=cred/munge', 'SlurmUser=root', 'SlurmdUser=root',
    `StateSaveLocation=${dir}/state`, `SlurmdSpoolDir=${dir}/spool`, `SlurmctldPidFile=${dir}/slurmctld.pid`,
    `SlurmdPidFile=${dir}/slurmd.pid`, `SlurmctldLogFile=${dir}/slurmctld.log`, `SlurmdLogFile=${dir}/slurmd.log`,
    'ProctrackType=proctrack/linuxproc', 'TaskPlugin=task/none', 'SwitchType=switch/none', 'MpiDefault=none',
    'ReturnToService=2', 'SchedulerType=sched/backfill', 'SelectType=select/cons_tres', 'SelectTypeParameters=CR_Core',
    'JobCompType=jobcomp/none', 'AccountingStorageType=accounting_storage/none', 'JobAcctGatherType=jobacct_gather/none',
    // the node's name is the test's own; slurmd -N takes it
    `NodeName=merian0 NodeAddr=127.0.0.1 NodeHostname=${os.hostname()} CPUs=${Math.max(1, os.cpus().length)} State=UNKNOWN`,
    'PartitionName=test Nodes=merian0 Default=YES MaxTime=INFINITE State=UP', ''].join('\n'));
  const env = { SLURM_CONF: conf };
  run(bins.slurmctld, ['-f', conf], env);
  pids.push(path.join(dir, 'slurmctld.pid'));
  run(bins.slurmd, ['-f', conf, '-N', 'merian0'], env);
  pids.push(path.join(dir, 'slurmd.pid'));
  for (let i = 0; i < 60; ++i) {
    const r = spawnSync('sinfo', ['-h', '-o', '%t'], { encoding: 'utf8', env: { ...process.env, ...env } });
    if (r.status === 0 && /^idle/m.test(r.stdout)) return env;
    sleep(500);
  }
  throw new Error(`the test's Slurm did not come up (node not idle after 30 s)\n${logs()}`);
}

function jobState(env, id) {
  const r = spawnSync('scontrol', ['show', 'job', id], { encoding: 'utf8', env: { ...process.env, ...env } });
  return /JobState=(\S+)/.exec(r.stdout)?.[1] ?? 'UNKNOWN';
}

test('a 4-shard job array and its dependent merge give one run\'s buildings', { skip: why, timeout: 900_000 }, () => {
  const env = startCluster();
  const out = path.join(dir, 'merged');
  const t0 = Date.now();
  const submit = () => run(path.join(repoRoot, 'scripts/slurm/submit.sh'), ['--shards', '4', '--output', out, '--work',
    path.join(dir, 'work'), '--tiler', tilerBin, helsinki, '--', '--no-ground'], env).trim().split('\n');
  const finish = (jobs) => {
    let state = 'PENDING';
    for (let i = 0; i < 1500 && !['COMPLETED', 'FAILED', 'CANCELLED', 'TIMEOUT', 'NODE_FAIL', 'OUT_OF_MEMORY'].includes(state); ++i) {
      sleep(400);
      state = jobState(env, jobs[1]);
    }
    assert.equal(state, 'COMPLETED', `merge job ${jobs[1]}: ${state}\n${logs()}`);
  };
  const ids = submit();
  assert.equal(ids.length, 2, ids.join(' '));
  finish(ids);
  const slurmMs = Date.now() - t0;
  const one = path.join(dir, 'one');
  const t1 = Date.now();
  tileOk([helsinki, '--no-ground', '--shard', '0/1', '-q', '-o', one]);
  const oneMs = Date.now() - t1;
  const a = report(one), m = report(out);
  assert.equal(m.merge.shards.length, 4);
  assert.equal(m.counts.buildings_out, a.counts.buildings_out);
  assert.equal(m.counts.buildings_in, a.counts.buildings_in);
  assert.deepEqual(leafBuildings(out), leafBuildings(one));
  const leaves = leafUris(one);
  assert.deepEqual(leafUris(out), leaves);
  for (const uri of leaves) assert.ok(readFileSync(path.join(out, uri)).equals(readFileSync(path.join(one, uri))), uri);
  // the same run submitted again after shard 2's output was lost: the finished
  // shards are kept (--resume), shard 2 is tiled anew, the merge is the same
  rmSync(path.join(dir, 'work', 'shard-2'), { recursive: true, force: true });
  finish(submit());
  const shardLog = (i) => readFileSync(path.join(dir, 'work', 'logs', `shard-${i}.log`), 'utf8');
  assert.deepEqual([0, 1, 2, 3].map((i) => /is up to date \(.*\): kept/.test(shardLog(i))), [true, true, false, true], logs());
  assert.deepEqual(leafUris(out), leaves);
  for (const uri of leaves) assert.ok(readFileSync(path.join(out, uri)).equals(readFileSync(path.join(one, uri))), uri);
  console.log(`slurm: 4 shards + merge ${(slurmMs / 1000).toFixed(1)} s wall (submit to merged), one run ${(oneMs / 1000).toFixed(1)} s; ` +
    `${m.counts.buildings_out} buildings in ${m.counts.tiles} leaves, identical`);
});

after(() => {
  // stop what the test started, by the pids it wrote, newest first
  for (const f of pids.reverse()) {
    try { process.kill(Number(readFileSync(f, 'utf8').trim()), 'SIGTERM'); } catch { /* not running */ }
  }
  if (dir) { sleep(1000); rmSync(dir, { recursive: true, force: true }); }
});
