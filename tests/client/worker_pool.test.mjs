// client/src/core/worker_pool.js over node's worker_threads (an adapter gives them the
// browser Worker's postMessage / onmessage / onerror): jobs spread over at most `size`
// workers and each comes back to its caller; transferred buffers move; a worker that
// dies fails its job as a value and is replaced; close() fails what is pending.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Worker } from 'node:worker_threads';
import { WorkerPool, transferables } from '../../client/src/core/worker_pool.js';

// A worker that echoes {id, ok, value: {n, bytes, thread}} after `ms`, or dies on n < 0.
const CODE = `
const { parentPort, threadId } = require('node:worker_threads');
parentPort.on('message', ({ id, n, ms, buffer }) => {
  if (n < 0) throw new Error('planted failure');
  setTimeout(() => parentPort.postMessage({ id, ok: true, value: { n: n * 2, bytes: buffer ? buffer.byteLength : 0, thread: threadId }, warnings: [] }), ms);
});`;

function nodeWorker(created) {
  const w = new Worker(CODE, { eval: true });
  created.push(w);
  const slot = {
    postMessage: (m, transfer) => w.postMessage(m, transfer),
    terminate: () => w.terminate(),
    set onmessage(fn) { w.on('message', (data) => fn({ data })); },
    set onerror(fn) { w.on('error', (e) => fn(e)); },
  };
  return slot;
}

test('jobs spread over the pool and each returns to its caller', async () => {
  const created = [];
  const pool = new WorkerPool({ size: 2, create: () => nodeWorker(created) });
  try {
    const buffers = [new ArrayBuffer(16), new ArrayBuffer(32)];
    const jobs = [1, 2, 3, 4, 5].map((n, i) => {
      const buffer = buffers[i];
      return pool.run({ n, ms: 20, buffer }, buffer ? [buffer] : []);
    });
    assert.equal(buffers[0].byteLength, 0, 'a transferred buffer leaves the caller');
    const rs = await Promise.all(jobs);
    assert.deepEqual(rs.map((r) => r.value.n), [2, 4, 6, 8, 10]);
    assert.deepEqual(rs.map((r) => r.value.bytes), [16, 32, 0, 0, 0]);
    assert.equal(created.length, 2, 'no more workers than the size');
    assert.equal(new Set(rs.map((r) => r.value.thread)).size, 2, 'both workers worked');
  } finally {
    pool.close();
  }
});

test('a worker that dies fails its job as a value and is replaced', async () => {
  const created = [];
  const pool = new WorkerPool({ size: 1, create: () => nodeWorker(created) });
  try {
    const bad = await pool.run({ n: -1, ms: 0 });
    assert.equal(bad.ok, false);
    assert.match(bad.error, /worker failed: planted failure/);
    const good = await pool.run({ n: 21, ms: 0 });
    assert.equal(good.value.n, 42);
    assert.equal(created.length, 2);
  } finally {
    pool.close();
  }
});

test('close fails queued jobs; a closed pool refuses new ones', async () => {
  const pool = new WorkerPool({ size: 1, create: () => nodeWorker([]) });
  const a = pool.run({ n: 1, ms: 200 });
  const b = pool.run({ n: 2, ms: 0 });
  pool.close();
  for (const r of await Promise.all([a, b])) assert.deepEqual([r.ok, r.error], [false, 'worker pool closed']);
  assert.equal((await pool.run({ n: 3, ms: 0 })).ok, false);
  assert.throws(() => new WorkerPool({ size: 0, create: () => null }), /at least 1/);
});

test('transferables lists each typed array buffer of a parsed tile once', () => {
  const positions = new Float32Array(6);
  const value = { positions, again: positions.subarray(3), indices: new Uint32Array(3), json: { a: [1, 2] }, nested: { n: new Uint8Array(2) } };
  const t = transferables(value);
  assert.equal(t.size, 3);
  assert.ok(t.has(positions.buffer));
});
