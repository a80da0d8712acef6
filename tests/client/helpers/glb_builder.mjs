// Builds small merian-shaped tile .glb files in JS (Draco via npm draco3d's
// encoder), so the client reader is tested without the C++ tiler. Follows
// docs/tile-format.md: glTF y-up positions, flat normals, _FEATURE_ID_0,
// CESIUM_primitive_outline indices into the *decoded* Draco vertices,
// EXT_mesh_features + EXT_structural_metadata with UINT32 string offsets.
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const draco3d = require('draco3d');

let encoderPromise = null;
let decoderPromise = null;
export function dracoEncoder() {
  encoderPromise ??= draco3d.createEncoderModule({});
  return encoderPromise;
}
export function dracoDecoder() {
  decoderPromise ??= draco3d.createDecoderModule({});
  return decoderPromise;
}

// Box buildings: [{x, z (tile-local east/north), w, d, h, props}] → flat-shaded
// triangle soup (24 vertices per box) in glTF y-up coordinates.
export function boxesMesh(boxes) {
  const pos = [];
  const nrm = [];
  const fid = [];
  const srf = [];
  const idx = [];
  boxes.forEach((b, f) => {
    const x0 = b.x, x1 = b.x + b.w, n0 = b.y, n1 = b.y + b.d, y0 = b.minHeight ?? 0, y1 = b.h;
    // glTF (x, y, z) = (east, up, -north)
    const P = (e, u, n) => [e, u, -n];
    const faces = [
      [[0, 1, 0], [P(x0, y1, n0), P(x1, y1, n0), P(x1, y1, n1), P(x0, y1, n1)]], // roof
      [[0, -1, 0], [P(x0, y0, n0), P(x0, y0, n1), P(x1, y0, n1), P(x1, y0, n0)]], // floor
      [[0, 0, 1], [P(x0, y0, n0), P(x1, y0, n0), P(x1, y1, n0), P(x0, y1, n0)]], // south
      [[0, 0, -1], [P(x1, y0, n1), P(x0, y0, n1), P(x0, y1, n1), P(x1, y1, n1)]], // north
      [[-1, 0, 0], [P(x0, y0, n1), P(x0, y0, n0), P(x0, y1, n0), P(x0, y1, n1)]], // west
      [[1, 0, 0], [P(x1, y0, n0), P(x1, y0, n1), P(x1, y1, n1), P(x1, y1, n0)]], // east
    ];
    for (const [n, quad] of faces) {
      const base = pos.length / 3;
      // surface tags (docs/tile-format.md): 0 ground, 1 wall, 2 roof
      const s = n[1] > 0 ? 2 : n[1] < 0 ? 0 : 1;
      for (const v of quad) { pos.push(...v); nrm.push(...n); fid.push(f); srf.push(s); }
      idx.push(base, base + 1, base + 2, base, base + 2, base + 3);
    }
  });
  return { positions: new Float32Array(pos), normals: new Float32Array(nrm), featureIds: new Float32Array(fid), surfaces: new Uint8Array(srf), indices: new Uint32Array(idx) };
}

// Outline = triangle edges used once within a flat face (quad diagonals are used twice).
export function outlineFromTriangles(indices) {
  const counts = new Map();
  for (let t = 0; t < indices.length; t += 3) {
    for (let e = 0; e < 3; e++) {
      const a = indices[t + e], b = indices[t + ((e + 1) % 3)];
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      counts.set(key, (counts.get(key) || 0) + 1);
    }
  }
  const out = [];
  for (const [key, c] of [...counts].sort()) if (c === 1) out.push(...key.split(',').map(Number));
  return new Uint32Array(out);
}

// withSurfaces: also _FEATURE_ID_1 (the surface tags) as a generic integer attribute.
export async function dracoEncode(mesh, withSurfaces = false) {
  const enc = await dracoEncoder();
  const builder = new enc.MeshBuilder();
  const dmesh = new enc.Mesh();
  const n = mesh.positions.length / 3;
  builder.AddFacesToMesh(dmesh, mesh.indices.length / 3, mesh.indices);
  const ids = {
    POSITION: builder.AddFloatAttributeToMesh(dmesh, enc.POSITION, n, 3, mesh.positions),
    NORMAL: builder.AddFloatAttributeToMesh(dmesh, enc.NORMAL, n, 3, mesh.normals),
    _FEATURE_ID_0: builder.AddUInt16Attribute(dmesh, enc.GENERIC, n, 1, Uint16Array.from(mesh.featureIds)),
  };
  if (withSurfaces) ids._FEATURE_ID_1 = builder.AddUInt8Attribute(dmesh, enc.GENERIC, n, 1, mesh.surfaces);
  const encoder = new enc.Encoder();
  encoder.SetAttributeQuantization(enc.POSITION, 14);
  encoder.SetAttributeQuantization(enc.NORMAL, 10);
  encoder.SetEncodingMethod(enc.MESH_EDGEBREAKER_ENCODING);
  const out = new enc.DracoInt8Array();
  const len = encoder.EncodeMeshToDracoBuffer(dmesh, out);
  if (!len) throw new Error('Draco encoding failed');
  const bytes = new Uint8Array(len);
  for (let i = 0; i < len; i++) bytes[i] = out.GetValue(i) & 0xff;
  enc.destroy(out); enc.destroy(encoder); enc.destroy(dmesh); enc.destroy(builder);
  return { bytes, ids };
}

// Decodes with the real decoder, to place outline indices on decoded vertices.
async function decodedTriangles(bytes) {
  const dec = await dracoDecoder();
  const decoder = new dec.Decoder();
  const m = new dec.Mesh();
  const status = decoder.DecodeArrayToMesh(bytes, bytes.byteLength, m);
  if (!status.ok()) throw new Error(status.error_msg());
  const nf = m.num_faces();
  const ptr = dec._malloc(nf * 12);
  decoder.GetTrianglesUInt32Array(m, nf * 12, ptr);
  const tri = new Uint32Array(dec.HEAPU32.buffer, ptr, nf * 3).slice();
  dec._free(ptr);
  const nv = m.num_points();
  dec.destroy(m); dec.destroy(decoder);
  return { tri, nv };
}

const pad4 = (n) => (n + 3) & ~3;

// glTF component types (glTF 2.0 §3.6.2.2)
const FLOAT = 5126, U16 = 5123, U8 = 5121, U32 = 5125;
const indexType = (vertexCount) => (vertexCount <= 65535 ? U16 : U32);
const indexBytes = (indices, vertexCount) =>
  new Uint8Array((vertexCount <= 65535 ? Uint16Array.from(indices) : Uint32Array.from(indices)).buffer);

// glTF 2.0 §5.1.1: POSITION accessors must carry min and max.
function positionBounds(p) {
  const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i++) { min[i % 3] = Math.min(min[i % 3], p[i]); max[i % 3] = Math.max(max[i % 3], p[i]); }
  return { min, max };
}

function stringColumn(strings) {
  const enc = new TextEncoder();
  const parts = strings.map((s) => enc.encode(s));
  const offsets = new Uint32Array(parts.length + 1);
  let total = 0;
  parts.forEach((p, i) => { offsets[i] = total; total += p.length; });
  offsets[parts.length] = total;
  const values = new Uint8Array(total);
  let o = 0;
  for (const p of parts) { values.set(p, o); o += p.length; }
  return { values, offsets: new Uint8Array(offsets.buffer) };
}

export const BUILDING_CLASS = {
  source_id: { type: 'STRING' },
  name: { type: 'STRING' },
  height: { type: 'SCALAR', componentType: 'FLOAT32' },
  min_height: { type: 'SCALAR', componentType: 'FLOAT32' },
  levels: { type: 'SCALAR', componentType: 'INT16', noData: -1 },
  building: { type: 'STRING' },
  roof_shape: { type: 'STRING' },
  fallbacks: { type: 'STRING' },
};

// boxes → a complete merian tile .glb (Uint8Array). options.draco=false writes plain
// accessors; options.surfaces adds the surface tags (_FEATURE_ID_1, second feature id
// set labelled "surface"); options.mutate(json, views) may break things for failure fixtures.
export async function buildTileGlb(boxes, options = {}) {
  const mesh = boxesMesh(boxes);
  const views = []; // Uint8Array per bufferView
  const addView = (bytes) => { views.push(bytes); return views.length - 1; };
  const json = {
    asset: { version: '2.0', generator: 'merian test builder' },
    scene: 0, scenes: [{ nodes: [0] }], nodes: [{ mesh: 0 }],
    materials: [{ pbrMetallicRoughness: { baseColorFactor: [1, 1, 1, 1] }, doubleSided: false }],
    meshes: [{ primitives: [{ mode: 4, material: 0, attributes: {}, extensions: {} }] }],
    accessors: [], bufferViews: [], buffers: [],
    extensionsUsed: ['EXT_mesh_features', 'EXT_structural_metadata', 'CESIUM_primitive_outline'],
  };
  const prim = json.meshes[0].primitives[0];
  const n = mesh.positions.length / 3;
  let vertexCount = n;
  let outline;
  if (options.draco !== false) {
    const { bytes, ids } = await dracoEncode(mesh, options.surfaces);
    const { tri, nv } = await decodedTriangles(bytes);
    vertexCount = nv;
    outline = outlineFromTriangles(tri);
    const bv = addView(bytes);
    prim.extensions.KHR_draco_mesh_compression = { bufferView: bv, attributes: ids };
    json.extensionsUsed.push('KHR_draco_mesh_compression');
    json.extensionsRequired = ['KHR_draco_mesh_compression'];
    // accessor types as the tiler writes them: the type Draco stores for the generic
    // attributes (KHR_draco_mesh_compression), 16-bit indices below 65536 vertices
    for (const [sem, type, componentType] of [['POSITION', 'VEC3', FLOAT], ['NORMAL', 'VEC3', FLOAT], ['_FEATURE_ID_0', 'SCALAR', U16],
      ...(options.surfaces ? [['_FEATURE_ID_1', 'SCALAR', U8]] : [])]) {
      json.accessors.push({ componentType, count: nv, type, ...(sem === 'POSITION' ? positionBounds(mesh.positions) : {}) });
      prim.attributes[sem] = json.accessors.length - 1;
    }
    json.accessors.push({ componentType: indexType(nv), count: tri.length, type: 'SCALAR' });
    prim.indices = json.accessors.length - 1;
  } else {
    const plain = [['POSITION', mesh.positions, 'VEC3', FLOAT], ['NORMAL', mesh.normals, 'VEC3', FLOAT],
      ['_FEATURE_ID_0', Uint16Array.from(mesh.featureIds), 'SCALAR', U16]];
    if (options.surfaces) plain.push(['_FEATURE_ID_1', Uint8Array.from(mesh.surfaces), 'SCALAR', U8]);
    for (const [sem, arr, type, componentType] of plain) {
      const bv = addView(new Uint8Array(arr.buffer));
      json.accessors.push({ bufferView: bv, componentType, count: n, type, ...(sem === 'POSITION' ? positionBounds(mesh.positions) : {}) });
      prim.attributes[sem] = json.accessors.length - 1;
    }
    const bv = addView(indexBytes(mesh.indices, n));
    json.accessors.push({ bufferView: bv, componentType: indexType(n), count: mesh.indices.length, type: 'SCALAR' });
    prim.indices = json.accessors.length - 1;
    outline = outlineFromTriangles(mesh.indices);
  }
  const obv = addView(indexBytes(outline, vertexCount));
  json.accessors.push({ bufferView: obv, componentType: indexType(vertexCount), count: outline.length, type: 'SCALAR' });
  prim.extensions.CESIUM_primitive_outline = { indices: json.accessors.length - 1 };
  prim.extensions.EXT_mesh_features = { featureIds: [{ featureCount: boxes.length, attribute: 0, propertyTable: 0 }] };
  if (options.surfaces) prim.extensions.EXT_mesh_features.featureIds.push({ featureCount: 3, attribute: 1, label: 'surface' });

  const props = {};
  for (const [key, def] of Object.entries(BUILDING_CLASS)) {
    const col = boxes.map((b, i) => (b.props && b.props[key] !== undefined ? b.props[key]
      : key === 'source_id' ? `way/${1000 + i}` : key === 'height' ? b.h : key === 'min_height' ? (b.minHeight ?? 0)
        : key === 'levels' ? -1 : key === 'building' ? 'yes' : ''));
    if (def.type === 'STRING') {
      const { values, offsets } = stringColumn(col);
      props[key] = { values: addView(values), stringOffsets: addView(offsets), stringOffsetType: 'UINT32' };
    } else {
      const Ctor = def.componentType === 'INT16' ? Int16Array : Float32Array;
      props[key] = { values: addView(new Uint8Array(Ctor.from(col).buffer)) };
    }
  }
  json.extensions = {
    EXT_structural_metadata: {
      schema: { id: 'merian', classes: { building: { properties: BUILDING_CLASS } } },
      propertyTables: [{ class: 'building', count: boxes.length, properties: props }],
    },
  };
  if (options.mutate) options.mutate(json, views);
  // Lay out the BIN chunk: each view 4-byte aligned.
  let total = 0;
  json.bufferViews = views.map((v) => {
    const bv = { buffer: 0, byteOffset: total, byteLength: v.byteLength };
    total = pad4(total + v.byteLength);
    return bv;
  });
  json.buffers = [{ byteLength: total }];
  if (options.mutateLayout) options.mutateLayout(json);
  const bin = new Uint8Array(total);
  json.bufferViews.forEach((bv, i) => { if (views[i]) bin.set(views[i].subarray(0, Math.min(views[i].byteLength, total - bv.byteOffset)), bv.byteOffset); });
  return { glb: packGlb(json, bin), vertexCount, outline, mesh };
}

export function packGlb(json, bin) {
  const jsonBytes = new TextEncoder().encode(JSON.stringify(json));
  const jlen = pad4(jsonBytes.length);
  const blen = bin ? pad4(bin.byteLength) : 0;
  const total = 12 + 8 + jlen + (bin ? 8 + blen : 0);
  const out = new Uint8Array(total);
  const dv = new DataView(out.buffer);
  dv.setUint32(0, 0x46546c67, true); dv.setUint32(4, 2, true); dv.setUint32(8, total, true);
  dv.setUint32(12, jlen, true); dv.setUint32(16, 0x4e4f534a, true);
  out.fill(0x20, 20, 20 + jlen); out.set(jsonBytes, 20);
  if (bin) {
    const o = 20 + jlen;
    dv.setUint32(o, blen, true); dv.setUint32(o + 4, 0x004e4942, true);
    out.set(bin, o + 8);
  }
  return out;
}
