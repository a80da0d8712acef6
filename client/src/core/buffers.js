// glTF bufferView and accessor access shared by the glb, metadata and edge readers
// (glTF 2.0 §3.6 "Binary Data Storage").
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

// glTF accessor componentType → typed array constructor (glTF §3.6.2.2).
const COMPONENT_ARRAYS = {
  5120: Int8Array,
  5121: Uint8Array,
  5122: Int16Array,
  5123: Uint16Array,
  5125: Uint32Array,
  5126: Float32Array,
};
const TYPE_SIZES = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };

// Little-endian reads per componentType (GLB is little-endian, glTF §4.4).
const DATA_VIEW_GETTERS = {
  5120: (dv, o) => dv.getInt8(o),
  5121: (dv, o) => dv.getUint8(o),
  5122: (dv, o) => dv.getInt16(o, true),
  5123: (dv, o) => dv.getUint16(o, true),
  5125: (dv, o) => dv.getUint32(o, true),
  5126: (dv, o) => dv.getFloat32(o, true),
};

// Reads a non-compressed accessor into a fresh typed array (count * components).
export function readAccessor(json, bin, index, what) {
  const accessors = json.accessors;
  if (!Number.isInteger(index) || !Array.isArray(accessors) || index < 0 || index >= accessors.length) {
    return fail(`${what}: accessor ${index} does not exist`);
  }
  const acc = accessors[index];
  const Ctor = COMPONENT_ARRAYS[acc.componentType];
  const comps = TYPE_SIZES[acc.type];
  if (!Ctor || !comps) return fail(`${what}: accessor ${index} has unsupported componentType ${acc.componentType} / type ${acc.type}`);
  const count = acc.count;
  if (!Number.isInteger(count) || count < 0) return fail(`${what}: accessor ${index} count ${count} is not a non-negative integer`);
  if (acc.bufferView === undefined) return fail(`${what}: accessor ${index} has no bufferView`);
  if (acc.sparse) return fail(`${what}: accessor ${index} is sparse (unsupported)`);
  const view = bufferViewBytes(json, bin, acc.bufferView, `${what} accessor ${index}`);
  if (!view.ok) return view;
  const elemSize = Ctor.BYTES_PER_ELEMENT * comps;
  const stride = view.value.byteStride || elemSize;
  const start = acc.byteOffset ?? 0;
  const bytes = view.value.bytes;
  if (count > 0 && start + stride * (count - 1) + elemSize > bytes.byteLength) {
    return fail(`${what}: accessor ${index} (${count} × ${acc.type}) overruns bufferView ${acc.bufferView}`);
  }
  const out = new Ctor(count * comps);
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const getter = DATA_VIEW_GETTERS[acc.componentType];
  for (let i = 0; i < count; i++) {
    const base = start + i * stride;
    for (let c = 0; c < comps; c++) out[i * comps + c] = getter(dv, base + c * Ctor.BYTES_PER_ELEMENT);
  }
  return ok(out);
}
