// glTF bufferView access shared by the glb and metadata readers.
import { ok, fail } from './result.js';

// Bytes of bufferView `index` (only buffer 0 = the GLB BIN chunk is supported,
// as merian writes it).
export function bufferViewBytes(json, bin, index, what) {
  const views = json.bufferViews;
  if (!Number.isInteger(index) || !Array.isArray(views) || index < 0 || index >= views.length) {
    return fail(`${what}: bufferView ${index} does not exist`);
  }
  const view = views[index];
  if ((view.buffer ?? 0) !== 0) return fail(`${what}: bufferView ${index} uses buffer ${view.buffer}; only the GLB BIN chunk is supported`);
  if (!bin) return fail(`${what}: bufferView ${index} but the GLB has no BIN chunk`);
  const start = view.byteOffset ?? 0;
  const len = view.byteLength;
  if (!Number.isInteger(start) || !Number.isInteger(len) || start < 0 || len < 0 || start + len > bin.byteLength) {
    return fail(`${what}: bufferView ${index} [${start}, +${len}) lies outside the ${bin.byteLength}-byte BIN chunk`);
  }
  return ok({ bytes: bin.subarray(start, start + len), byteStride: view.byteStride ?? 0 });
}

