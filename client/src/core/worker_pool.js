// A fixed pool of workers that run one job each at a time (tile parsing off the main
// thread, docs/rendering.md "Loading"). No GL and no DOM: `create()` returns anything
// with postMessage(message, transfer) and an `onmessage` / `onerror` slot (a browser
// Worker, or an adapter over node's worker_threads in tests). A job is
// {id, ...payload}; the worker answers {id, ...reply}. Jobs queue while every worker is
// busy and go to the first idle one; a worker error fails its job as a value.
export class WorkerPool {
  constructor({ size, create }) {
    if (!(size >= 1)) throw new Error(`worker pool size ${size}: at least 1`);
    this.create = create;
    this.size = size;
    this.workers = [];
    this.idle = [];
    this.queue = [];
    this.jobs = new Map();
    this.nextId = 1;
    this.closed = false;
  }

  // Result-shaped reply of the worker, or {ok: false, error} when the worker failed.
  run(payload, transfer = []) {
    if (this.closed) return Promise.resolve({ ok: false, error: 'worker pool closed', warnings: [] });
    return new Promise((resolve) => {
      this.queue.push({ id: this.nextId++, payload, transfer, resolve });
      this.pump();
    });
  }

  pump() {
    while (this.queue.length) {
      const w = this.idle.pop() ?? (this.workers.length < this.size ? this.spawn() : null);
      if (!w) return;
      const job = this.queue.shift();
      w.job = job;
      this.jobs.set(job.id, w);
      w.worker.postMessage({ id: job.id, ...job.payload }, job.transfer);
    }
  }

  spawn() {
    const slot = { worker: this.create(), job: null };
    slot.worker.onmessage = (e) => this.finish(slot, e.data);
    slot.worker.onerror = (e) => {
      // a worker that threw outside a job's handler: fail its job, replace it
      const message = e && (e.message || (e.error && e.error.message));
      this.finish(slot, { id: slot.job && slot.job.id, ok: false, error: `worker failed: ${message || 'unknown error'}`, warnings: [] }, true);
    };
    this.workers.push(slot);
    return slot;
  }

  finish(slot, data, broken = false) {
    const job = slot.job;
    if (!job || !data || data.id !== job.id) return;
    slot.job = null;
    this.jobs.delete(job.id);
    const { id, ...reply } = data;
    void id;
    if (broken) {
      this.workers.splice(this.workers.indexOf(slot), 1);
      if (slot.worker.terminate) slot.worker.terminate();
    } else {
      this.idle.push(slot);
    }
    job.resolve(reply);
    this.pump();
  }

  close() {
    this.closed = true;
    for (const s of this.workers) if (s.worker.terminate) s.worker.terminate();
    for (const job of this.queue) job.resolve({ ok: false, error: 'worker pool closed', warnings: [] });
    for (const s of this.workers) if (s.job) s.job.resolve({ ok: false, error: 'worker pool closed', warnings: [] });
    this.workers = [];
    this.idle = [];
    this.queue = [];
  }
}

// The ArrayBuffers of a parsed tile's typed arrays, to transfer instead of copying.
export function transferables(value, out = new Set(), seen = new Set()) {
  if (!value || typeof value !== 'object' || seen.has(value)) return out;
  seen.add(value);
  if (ArrayBuffer.isView(value)) { out.add(value.buffer); return out; }
  if (value instanceof ArrayBuffer) { out.add(value); return out; }
  for (const v of Array.isArray(value) ? value : Object.values(value)) transferables(v, out, seen);
  return out;
}
