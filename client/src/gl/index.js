// WebGL2 runner of shaders/passes.json (README.md).
export { createNprRenderer } from './npr_renderer.js';
export { validateStyle } from './style.js';
export { uploadPrimitive, disposeDrawable } from './upload.js';
export { loadPassGraph } from './load.js';
