// Tile parsing off the main thread: a pool of module workers (ui/parse_worker.js over
// core/worker_pool.js) that decode Draco, the property table, the edge records and
// the shadow volume; the main thread only uploads. The pool has one worker per core
// beyond the page's own, at least one, at most 4.
import { WorkerPool } from '../core/worker_pool.js';

export function defaultParseWorkers() {
  const cores = (globalThis.navigator && navigator.hardwareConcurrency) || 2;
  return Math.max(1, Math.min(4, cores - 1));
}

// Returns {parse(buffer, name) → Promise<Result>, close(), size}, or null where the
// browser has no module workers (the viewer then parses on its own thread).
export function createTileParser({ size = defaultParseWorkers(), dracoBase = '/vendor/draco3d/' } = {}) {
  if (typeof Worker !== 'function' || size < 1) return null;
  const url = new URL('./parse_worker.js', import.meta.url);
  const pool = new WorkerPool({ size, create: () => new Worker(url, { type: 'module', name: 'merian-parse' }) });
  return {
    size,
    // the buffer is transferred to the worker: the caller must not use it afterwards
    parse: (buffer, name) => pool.run({ type: 'parse', buffer, name, dracoBase, requireDraco: false }, [buffer]),
    close: () => pool.close(),
  };
}
