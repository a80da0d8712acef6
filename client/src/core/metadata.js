// EXT_structural_metadata property tables → plain arrays per property
// (3D Metadata Specification, "Binary Table Format"; glTF EXT_structural_metadata).
// Supported: SCALAR of every component type, STRING (any stringOffsetType),
// BOOLEAN (bitstream), ENUM (values mapped to names), VECn/MATn (one array per
// row), fixed-length and variable-length (arrayOffsets) arrays of those.
// Returns Result<{class, count, properties: {name: Array}}>; never throws.
import { ok, fail } from './result.js';
import { bufferViewBytes } from './buffers.js';

const COMPONENTS = {
  INT8: [Int8Array, 'getInt8'],
  UINT8: [Uint8Array, 'getUint8'],
  INT16: [Int16Array, 'getInt16'],
  UINT16: [Uint16Array, 'getUint16'],
  INT32: [Int32Array, 'getInt32'],
  UINT32: [Uint32Array, 'getUint32'],
  INT64: [BigInt64Array, 'getBigInt64'],
  UINT64: [BigUint64Array, 'getBigUint64'],
  FLOAT32: [Float32Array, 'getFloat32'],
  FLOAT64: [Float64Array, 'getFloat64'],
};
const TYPE_COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };

export function decodePropertyTable(json, bin, tableIndex, name = 'glb') {
  const ext = json.extensions && json.extensions.EXT_structural_metadata;
  const what = `${name} EXT_structural_metadata propertyTables[${tableIndex}]`;
  if (!ext) return fail(`${what}: no EXT_structural_metadata at the glTF root`);
  if (ext.schemaUri && !ext.schema) return fail(`${what}: external schemaUri is not supported`);
  const table = Array.isArray(ext.propertyTables) ? ext.propertyTables[tableIndex] : undefined;
  if (!table) return fail(`${what}: does not exist`);
  const cls = ext.schema && ext.schema.classes && ext.schema.classes[table.class];
  if (!cls) return fail(`${what}: class ${table.class} not in the schema`);
  const count = table.count;
  if (!Number.isInteger(count) || count < 0) return fail(`${what}: count ${count} is not a non-negative integer`);
  const properties = {};
  for (const [key, prop] of Object.entries(table.properties || {})) {
    const def = cls.properties && cls.properties[key];
    const pwhat = `${what} property ${key}`;
    if (!def) return fail(`${pwhat}: not defined in class ${table.class}`);
    const values = decodeProperty(json, bin, ext.schema, def, prop, count, pwhat);
    if (!values.ok) return values;
    properties[key] = values.value;
  }
  // A property left out of the table reads as its class default on every row
  // (EXT_structural_metadata: an optional property may be omitted).
  for (const [key, def] of Object.entries(cls.properties || {})) {
    if (!(key in properties) && def.default !== undefined) properties[key] = new Array(count).fill(def.default);
  }
  return ok({ class: table.class, count, properties });
}

function readOffsets(json, bin, viewIndex, type, n, what) {
  const comp = COMPONENTS[type || 'UINT32'];
  if (!comp || !['UINT8', 'UINT16', 'UINT32', 'UINT64'].includes(type || 'UINT32')) return fail(`${what}: offset type ${type} invalid`);
  const view = bufferViewBytes(json, bin, viewIndex, what);
  if (!view.ok) return view;
  const bytes = view.value.bytes;
  const size = comp[0].BYTES_PER_ELEMENT;
  if (bytes.byteLength < n * size) return fail(`${what}: ${bytes.byteLength} bytes hold fewer than ${n} offsets`);
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const out = new Array(n);
  for (let i = 0; i < n; i++) {
    const v = dv[comp[1]](i * size, true);
    out[i] = Number(v);
    if (i > 0 && out[i] < out[i - 1]) return fail(`${what}: offsets decrease at ${i} (${out[i - 1]} → ${out[i]})`);
  }
  return ok(out);
}

function decodeProperty(json, bin, schema, def, prop, count, what) {
  if (!prop || prop.values === undefined) return fail(`${what}: no values bufferView`);
  const values = bufferViewBytes(json, bin, prop.values, what);
  if (!values.ok) return values;
  const bytes = values.value.bytes;
  const type = def.type;

  // Element counts per row: fixed (count or 1) or from arrayOffsets.
  let rowStart = null; // element index where each row starts (for arrays)
  const isVarArray = def.array && !Number.isInteger(def.count);
  if (isVarArray) {
    const offs = readOffsets(json, bin, prop.arrayOffsets, prop.arrayOffsetType, count + 1, `${what} arrayOffsets`);
    if (!offs.ok) return offs;
    rowStart = offs.value;
  }
  const perRow = def.array && !isVarArray ? def.count : 1;
  const totalElems = rowStart ? rowStart[count] : count * perRow;

  let elems; // flat array of element values
  if (type === 'STRING') {
    const offs = readOffsets(json, bin, prop.stringOffsets, prop.stringOffsetType, totalElems + 1, `${what} stringOffsets`);
    if (!offs.ok) return offs;
    const o = offs.value;
    if (o[totalElems] > bytes.byteLength) return fail(`${what}: string offsets reach byte ${o[totalElems]} past the ${bytes.byteLength}-byte values`);
    const decoder = new TextDecoder('utf-8', { fatal: true });
    elems = new Array(totalElems);
    const noData = def.noData !== undefined && !def.array ? def.noData : undefined;
    try {
      for (let i = 0; i < totalElems; i++) {
        const v = decoder.decode(bytes.subarray(o[i], o[i + 1]));
        elems[i] = noData !== undefined && v === noData ? def.default ?? null : v;
      }
    } catch (err) {
      return fail(`${what}: invalid UTF-8 (${err.message})`);
    }
  } else if (type === 'BOOLEAN') {
    if (bytes.byteLength * 8 < totalElems) return fail(`${what}: ${bytes.byteLength} bytes hold fewer than ${totalElems} booleans`);
    elems = new Array(totalElems);
    for (let i = 0; i < totalElems; i++) elems[i] = ((bytes[i >> 3] >> (i & 7)) & 1) === 1;
  } else if (type === 'ENUM' || TYPE_COMPONENTS[type]) {
    let compType = def.componentType;
    let enumNames = null;
    if (type === 'ENUM') {
      const en = schema.enums && schema.enums[def.enumType];
      if (!en) return fail(`${what}: enum ${def.enumType} not in the schema`);
      compType = en.valueType || 'UINT16';
      enumNames = new Map((en.values || []).map((v) => [v.value, v.name]));
    }
    const comp = COMPONENTS[compType];
    if (!comp) return fail(`${what}: componentType ${compType} invalid`);
    const comps = type === 'ENUM' ? 1 : TYPE_COMPONENTS[type];
    const size = comp[0].BYTES_PER_ELEMENT;
    const n = totalElems * comps;
    if (bytes.byteLength < n * size) return fail(`${what}: ${bytes.byteLength} bytes hold fewer than ${n} ${compType} values`);
    const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const scale = def.scale ?? prop.scale;
    const offset = def.offset ?? prop.offset;
    const flat = new Array(n);
    // noData (3D Metadata spec) is compared with the raw value, before offset/scale;
    // such values read as the class default, or null (as CesiumJS reads them).
    const noData = comps === 1 && def.noData !== undefined && !def.array ? def.noData : undefined;
    for (let i = 0; i < n; i++) {
      let v = dv[comp[1]](i * size, true);
      if (typeof v === 'bigint' && v <= BigInt(Number.MAX_SAFE_INTEGER) && v >= BigInt(-Number.MAX_SAFE_INTEGER)) v = Number(v);
      const raw = enumNames && enumNames.has(v) ? enumNames.get(v) : v;
      if (noData !== undefined && (raw === noData || v === noData)) { flat[i] = def.default ?? null; continue; }
      if (typeof v === 'number' && (scale !== undefined || offset !== undefined)) {
        // Transforms apply only to normalized or float properties (3D Metadata spec).
        v = v * (scale ?? 1) + (offset ?? 0);
      }
      flat[i] = v;
    }
    if (enumNames) {
      elems = flat.map((v) => (v !== null && enumNames.has(v) ? enumNames.get(v) : v));
    } else if (comps === 1) {
      elems = flat;
    } else {
      elems = new Array(totalElems);
      for (let i = 0; i < totalElems; i++) elems[i] = flat.slice(i * comps, (i + 1) * comps);
    }
  } else {
    return fail(`${what}: type ${type} unsupported`);
  }

  if (!def.array) return ok(elems);
  const rows = new Array(count);
  for (let r = 0; r < count; r++) {
    rows[r] = rowStart ? elems.slice(rowStart[r], rowStart[r + 1]) : elems.slice(r * perRow, (r + 1) * perRow);
  }
  return ok(rows);
}
