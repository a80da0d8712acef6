// Loads the Draco decoder in the browser without a bundler: the npm package's
// emscripten build, served at /vendor/draco3d/, defines a global
// DracoDecoderModule when loaded as a classic script; its wasm sits beside it.
export function loadDracoDecoder(base = '/vendor/draco3d/') {
  return new Promise((resolve, reject) => {
    const start = () => {
      globalThis.DracoDecoderModule({ locateFile: (file) => base + file })
        .then(resolve, (err) => reject(new Error(`Draco decoder failed to start: ${err && err.message ? err.message : err}`)));
    };
    if (typeof globalThis.DracoDecoderModule === 'function') { start(); return; }
    const s = document.createElement('script');
    s.src = base + 'draco_decoder_nodejs.js';
    s.onload = () => (typeof globalThis.DracoDecoderModule === 'function' ? start() : reject(new Error('Draco decoder script defined no DracoDecoderModule')));
    s.onerror = () => reject(new Error(`Draco decoder script ${s.src} did not load`));
    document.head.appendChild(s);
  });
}
