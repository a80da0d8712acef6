// Module worker that parses tile .glb files off the main thread (docs/rendering.md
// "Loading"): Draco decoding, the property table, the edge records and the shadow
// volume (client/src/core/glb.js) — everything but the GL upload. Jobs come from
// core/worker_pool.js: {id, type: 'parse', buffer, name, dracoBase} → {id, ...Result}
// with the typed arrays transferred, not copied.
import { parseGlb } from '../core/glb.js';
import { transferables } from '../core/worker_pool.js';

let draco = null;

// The npm draco3d emscripten build defines a global DracoDecoderModule when run as a
// classic script; a module worker has no importScripts, so the script text is run by
// an indirect eval (global scope), then the module starts with its wasm beside it.
async function decoder(base) {
  if (!draco) {
    draco = (async () => {
      if (typeof globalThis.DracoDecoderModule !== 'function') {
        const res = await fetch(`${base}draco_decoder_nodejs.js`);
        if (!res.ok) throw new Error(`Draco decoder script: HTTP ${res.status}`);
        (0, eval)(await res.text());
      }
      if (typeof globalThis.DracoDecoderModule !== 'function') throw new Error('Draco decoder script defined no DracoDecoderModule');
      return globalThis.DracoDecoderModule({ locateFile: (file) => base + file });
    })();
  }
  return draco;
}

self.onmessage = async (e) => {
  const { id, buffer, name, dracoBase, requireDraco } = e.data;
  let reply;
  try {
    const d = await decoder(dracoBase);
    const t0 = performance.now();
    const r = parseGlb(buffer, { draco: d, name, requireDraco });
    reply = r.ok ? { ...r, parseMs: performance.now() - t0 } : r;
  } catch (err) {
    reply = { ok: false, error: `${name}: ${err && err.message ? err.message : err}`, warnings: [] };
  }
  self.postMessage({ id, ...reply }, reply.ok ? [...transferables(reply.value)] : []);
};
