// The one JS reader of merian tile content (docs/tile-format.md, ".glb content").
// Parses a binary glTF 2.0 (glTF spec §4.4 "GLB File Format Specification"):
// JSON + BIN chunks, KHR_draco_mesh_compression geometry, CESIUM_primitive_outline
// indices, EXT_mesh_features ids and the EXT_structural_metadata property table.
// No GL; runs in node and the browser. The Draco decoder module is passed in
// (node: npm draco3d's createDecoderModule(); browser: the served script).
// Never throws: every failure is a value {ok: false, error} naming object and reason.
import { ok, fail } from './result.js';
import { decodePropertyTable } from './metadata.js';
import { bufferViewBytes, readAccessor } from './buffers.js';
import { deriveNprEdges } from './npr_edges.js';
import { deriveShadowVolume } from './shadow_volume.js';
import { deriveFacades, entranceMetres } from './facades.js';
import { instancingNodes, readInstances, expandInstances, concatParts } from './instancing.js';

export { bufferViewBytes };

const GLB_MAGIC = 0x46546c67; // 'glTF'
const CHUNK_JSON = 0x4e4f534a; // 'JSON'
const CHUNK_BIN = 0x004e4942; // 'BIN\0'

// Splits a GLB into {json, bin}. bin is a Uint8Array view (possibly null).
export function readGlbChunks(buffer, name = 'glb') {
  const bytes = toBytes(buffer);
  if (!bytes) return fail(`${name}: not an ArrayBuffer or typed array`);
  if (bytes.byteLength < 20) return fail(`${name}: ${bytes.byteLength} bytes, shorter than a GLB header`);
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (dv.getUint32(0, true) !== GLB_MAGIC) return fail(`${name}: bad magic (not a binary glTF)`);
  const version = dv.getUint32(4, true);
  if (version !== 2) return fail(`${name}: GLB version ${version}, expected 2`);
  const length = dv.getUint32(8, true);
  if (length > bytes.byteLength) return fail(`${name}: header length ${length} exceeds the ${bytes.byteLength} bytes received (truncated)`);
  let offset = 12;
  let json = null;
  let bin = null;
  let index = 0;
  while (offset + 8 <= length) {
    const chunkLength = dv.getUint32(offset, true);
    const chunkType = dv.getUint32(offset + 4, true);
    const start = offset + 8;
    if (start + chunkLength > length) return fail(`${name}: chunk ${index} (${chunkLength} bytes) runs past the end of the file`);
    if (index === 0) {
      if (chunkType !== CHUNK_JSON) return fail(`${name}: first chunk is not JSON`);
      let text;
      try {
        text = new TextDecoder('utf-8', { fatal: true }).decode(bytes.subarray(start, start + chunkLength));
        json = JSON.parse(text);
      } catch (err) {
        return fail(`${name}: JSON chunk does not parse: ${err.message}`);
      }
      if (!json || typeof json !== 'object' || Array.isArray(json)) return fail(`${name}: JSON chunk is not an object`);
    } else if (chunkType === CHUNK_BIN && bin === null) {
      bin = bytes.subarray(start, start + chunkLength);
    }
    // Chunks are 4-byte aligned (GLB spec); unknown chunk types are skipped.
    offset = start + ((chunkLength + 3) & ~3);
    index += 1;
  }
  if (!json) return fail(`${name}: no JSON chunk`);
  return ok({ json, bin });
}

function toBytes(buffer) {
  if (buffer instanceof ArrayBuffer) return new Uint8Array(buffer);
  if (ArrayBuffer.isView(buffer)) return new Uint8Array(buffer.buffer, buffer.byteOffset, buffer.byteLength);
  return null;
}

// Decodes a Draco mesh: indices (Uint32Array) and the named attributes as Float32Arrays.
// attributeIds: {POSITION: uniqueId, ...} from KHR_draco_mesh_compression.attributes.
export function decodeDracoMesh(draco, bytes, attributeIds, what) {
  if (!draco || typeof draco.Decoder !== 'function') return fail(`${what}: no Draco decoder module given`);
  let decoder = null;
  let mesh = null;
  try {
    decoder = new draco.Decoder();
    mesh = new draco.Mesh();
    const status = decoder.DecodeArrayToMesh(bytes, bytes.byteLength, mesh);
    if (!status.ok() || mesh.ptr === 0) return fail(`${what}: Draco decoding failed: ${status.error_msg()}`);
    const numPoints = mesh.num_points();
    const numFaces = mesh.num_faces();
    const indices = copyFromHeap(draco, numFaces * 3, Uint32Array, (len, ptr) =>
      decoder.GetTrianglesUInt32Array(mesh, len, ptr));
    if (!indices) return fail(`${what}: Draco triangle indices could not be read`);
    const attributes = {};
    for (const [semantic, uniqueId] of Object.entries(attributeIds)) {
      const attr = decoder.GetAttributeByUniqueId(mesh, uniqueId);
      if (!attr || attr.ptr === 0) return fail(`${what}: Draco attribute ${semantic} (unique id ${uniqueId}) missing`);
      const comps = attr.num_components();
      const data = copyFromHeap(draco, numPoints * comps, Float32Array, (len, ptr) =>
        decoder.GetAttributeDataArrayForAllPoints(mesh, attr, draco.DT_FLOAT32, len, ptr));
      if (!data) return fail(`${what}: Draco attribute ${semantic} could not be read`);
      attributes[semantic] = { data, components: comps };
    }
    return ok({ indices, attributes, vertexCount: numPoints });
  } catch (err) {
    return fail(`${what}: Draco decoder threw: ${err && err.message ? err.message : err}`);
  } finally {
    if (mesh) draco.destroy(mesh);
    if (decoder) draco.destroy(decoder);
  }
}

function copyFromHeap(draco, n, Ctor, fill) {
  const byteLength = n * Ctor.BYTES_PER_ELEMENT;
  const ptr = draco._malloc(Math.max(byteLength, 4));
  try {
    if (!fill(byteLength, ptr)) return null;
    // The heap may have grown during decoding: take the current buffer.
    const heap = Ctor === Float32Array ? draco.HEAPF32 : draco.HEAPU32;
    return new Ctor(heap.buffer, ptr, n).slice();
  } finally {
    draco._free(ptr);
  }
}

const ATTRIBUTE_COMPONENTS = { POSITION: 3, NORMAL: 3, _FEATURE_ID_0: 1 };

// Surface tag → name (docs/tile-format.md "Surface tags"): the building surfaces,
// then the ground classes of ground tiles (config/ground.json "classes").
export const SURFACE_NAMES = ['ground', 'wall', 'roof', 'street', 'rail', 'pedestrian', 'water', 'green', 'wood'];
// Building tiles count 3 surfaces, ground tiles every class.
const SURFACE_COUNTS = [3, SURFACE_NAMES.length];

// The attribute of the EXT_mesh_features feature id set labelled "surface"
// ("_FEATURE_ID_<n>"), or null when the primitive has none.
function findSurfaceSet(prim, what) {
  const sets = prim.extensions?.EXT_mesh_features?.featureIds;
  if (!Array.isArray(sets)) return ok(null);
  const set = sets.find((f) => f && f.label === 'surface');
  if (!set) return ok(null);
  if (!Number.isInteger(set.attribute) || set.attribute < 0 || !SURFACE_COUNTS.includes(set.featureCount)) {
    return fail(`${what} EXT_mesh_features: the "surface" set needs an attribute and featureCount ${SURFACE_COUNTS.join(' or ')}`);
  }
  return ok({ attribute: `_FEATURE_ID_${set.attribute}`, count: set.featureCount });
}

// Parses a merian tile .glb. Returns Result<{
//   json, vertexCount, positions (Float32Array xyz, glTF y-up, tile-local metres),
//   normals (Float32Array|null), featureIds (Float32Array|null), indices (Uint32Array),
//   surfaces (Uint8Array|null: per vertex 0 ground, 1 wall, 2 roof — SURFACE_NAMES),
//   outlineIndices (Uint32Array|null, line pairs), nprEdges (npr_edges.js|null), featureCount
//   (distinct feature ids of the vertices; propertyTable.count rows may be more),
//   propertyTable ({class, count, properties: {name: array}}|null), bounds {min, max},
//   shadowVolume ({positions, normals, featureIds, indices, vertexCount, casters, repaired, leftOut,
//     quads}|null: derived from the primitive where it carries MERIAN_shadow_volume)
// }>.
// options: {draco (decoder module), name (for messages), requireDraco (default false)}.
export function parseGlb(buffer, options = {}) {
  const name = options.name || 'glb';
  try {
    return parseGlbUnsafe(buffer, options, name);
  } catch (err) {
    // Defensive: malformed input must become a value, never an exception.
    return fail(`${name}: ${err && err.message ? err.message : err}`);
  }
}

function parseGlbUnsafe(buffer, options, name) {
  const chunks = readGlbChunks(buffer, name);
  if (!chunks.ok) return chunks;
  const { json, bin } = chunks.value;
  const warnings = [];
  if (!json.asset || typeof json.asset.version !== 'string' || !json.asset.version.startsWith('2.')) {
    return fail(`${name}: asset.version missing or not 2.x`);
  }
  const supported = new Set(['KHR_draco_mesh_compression', 'EXT_mesh_features', 'EXT_structural_metadata', 'CESIUM_primitive_outline',
    'EXT_mesh_gpu_instancing']);
  for (const ext of json.extensionsRequired || []) {
    if (!supported.has(ext)) return fail(`${name}: required extension ${ext} is not supported`);
  }
  const instanced = instancingNodes(json);
  if (instanced.length) return parseInstanced(json, bin, instanced, options, name, warnings);
  const mesh = json.meshes && json.meshes[0];
  if (!mesh || !Array.isArray(mesh.primitives) || mesh.primitives.length === 0) return fail(`${name}: no mesh with a primitive`);
  const drawn = json.meshes.reduce((n, m) => n + (m.primitives || []).length, 0);
  if (drawn > 1) warnings.push(`${name}: only the first primitive of the first mesh is read`);
  const prim = mesh.primitives[0];
  const what = `${name} mesh 0 primitive 0`;
  const read = readTrianglePrimitive(json, bin, prim, options, what, warnings);
  if (!read.ok) return read;
  const { data, indices, vertexCount, surfaces, outlineIndices } = read.value;

  // EXT_mesh_features: feature count and the property table it points to.
  let featureCount = 0;
  let tableIndex = null;
  const features = prim.extensions && prim.extensions.EXT_mesh_features;
  if (features) {
    const fid = (features.featureIds || []).find((f) => f && f.label !== 'surface');
    if (!fid || !Number.isInteger(fid.featureCount)) return fail(`${what} EXT_mesh_features: featureIds[0].featureCount missing`);
    featureCount = fid.featureCount;
    if (fid.attribute !== undefined && fid.attribute !== 0) warnings.push(`${what}: feature id attribute ${fid.attribute}, only _FEATURE_ID_0 is read`);
    if (fid.propertyTable !== undefined) tableIndex = fid.propertyTable;
  }

  return finishTile(json, bin, name, prim, what, { data, indices, vertexCount, surfaces, outlineIndices }, features, featureCount, tableIndex, warnings);
}

// The property table, feature ids, edge records and shadow volume of a tile's
// (merged) primitive: the parse's value.
function finishTile(json, bin, name, prim, what, geometry, features, featureCount, tableIndex, warnings) {
  const { data, indices, vertexCount, surfaces, outlineIndices, instanced = false } = geometry;
  let propertyTable = null;
  if (tableIndex !== null) {
    const table = decodePropertyTable(json, bin, tableIndex, name);
    if (!table.ok) return table;
    propertyTable = table.value;
    // featureCount counts the distinct ids the vertices carry (EXT_mesh_features); rows
    // without vertices are in the table only, so it may hold more rows, never fewer
    if (propertyTable.count < featureCount) {
      return fail(`${name}: property table ${tableIndex} has ${propertyTable.count} rows but EXT_mesh_features declares ${featureCount} features`);
    }
  }
  if (features && data._FEATURE_ID_0) {
    const ids = data._FEATURE_ID_0;
    const rows = propertyTable ? propertyTable.count : featureCount;
    const distinct = new Uint8Array(rows);
    let n = 0;
    for (let i = 0; i < ids.length; i++) {
      const v = ids[i];
      if (!(v >= 0 && v < rows && Number.isInteger(v))) {
        return fail(`${what}: _FEATURE_ID_0 value ${v} at vertex ${i} outside 0..${rows - 1}`);
      }
      if (!distinct[v]) distinct[v] = 1, ++n;
    }
    if (n !== featureCount) warnings.push(`${what}: EXT_mesh_features declares ${featureCount} features, the vertices carry ${n}`);
  }

  // MERIAN_npr_edges: what stylized strokes need per principal edge, derived from the
  // decoded primitive, its outline and the buildings' source ids (seeds).
  let nprEdges = null;
  const npr = prim.extensions && prim.extensions.MERIAN_npr_edges;
  if (npr) {
    if (npr.version !== 2) return fail(`${what} MERIAN_npr_edges: version 2 expected (the records are derived from the primitive)`);
    if (!outlineIndices) return fail(`${what} MERIAN_npr_edges: needs CESIUM_primitive_outline`);
    const sourceIds = propertyTable?.properties?.source_id ?? [];
    const e = deriveNprEdges({ positions: data.POSITION, normals: data.NORMAL || null, featureIds: data._FEATURE_ID_0 || null,
      indices, outline: outlineIndices, sourceIds }, what);
    if (!e.ok) return e;
    nprEdges = e.value;
  }

  const shadow = readShadowVolume(prim, data, indices, what);
  if (!shadow.ok) return shadow;

  // façade parameters (docs/tile-format.md "Façades"), derived from the primitive and
  // the rows' levels and source ids
  // (the buildings' walls: an instanced prototype, a tree's trunk, has none)
  const facades = !instanced && data.NORMAL && data._FEATURE_ID_0 && vertexCount
    ? deriveFacades({ positions: data.POSITION, normals: data.NORMAL, featureIds: data._FEATURE_ID_0, surfaces, indices,
      levels: Array.from(propertyTable?.properties?.levels ?? []), sourceIds: propertyTable?.properties?.source_id ?? [],
      doors: Array.from(propertyTable?.properties?.entrances ?? [], entranceMetres) })
    : null;

  return ok({
    json,
    shadowVolume: shadow.value,
    vertexCount,
    positions: data.POSITION,
    normals: data.NORMAL || null,
    featureIds: data._FEATURE_ID_0 || null,
    surfaces,
    indices,
    outlineIndices,
    nprEdges,
    facades,
    featureCount,
    propertyTable,
    bounds: computeBounds(data.POSITION),
  }, warnings);
}

// One triangle primitive: its geometry, surface tags and outline.
// Result<{data, indices, vertexCount, surfaces, outlineIndices}> (warnings pushed to `warnings`).
function readTrianglePrimitive(json, bin, prim, options, what, warnings) {
  if ((prim.mode ?? 4) !== 4) return fail(`${what}: mode ${prim.mode}, expected 4 (triangles)`);
  const attrs = prim.attributes || {};
  if (attrs.POSITION === undefined) return fail(`${what}: no POSITION attribute`);
  const posAcc = json.accessors && json.accessors[attrs.POSITION];
  if (!posAcc) return fail(`${what}: POSITION accessor ${attrs.POSITION} does not exist`);
  // glTF 2.0 §5.1.1 requires POSITION min/max; CesiumJS fails tiles without them.
  if (!Array.isArray(posAcc.min) || !Array.isArray(posAcc.max)) warnings.push(`${what}: POSITION accessor has no min/max (required by glTF 2.0)`);

  // Surface tags: the EXT_mesh_features set labelled "surface" (docs/tile-format.md
  // "Surface tags"), read with the other attributes.
  const surfaceSet = findSurfaceSet(prim, what);
  if (!surfaceSet.ok) return surfaceSet;
  const surfaceAttr = surfaceSet.value && surfaceSet.value.attribute;
  const semantics = surfaceAttr ? { ...ATTRIBUTE_COMPONENTS, [surfaceAttr]: 1 } : ATTRIBUTE_COMPONENTS;
  const geometry = readPrimitiveGeometry(json, bin, prim, semantics, options, what);
  if (!geometry.ok) return geometry;
  const { data, indices, vertexCount } = geometry.value;
  let surfaces = null;
  if (surfaceAttr) {
    const tags = data[surfaceAttr];
    if (!tags) return fail(`${what}: the "surface" feature id set names ${surfaceAttr}, which the primitive lacks`);
    const count = surfaceSet.value.count;
    surfaces = new Uint8Array(tags.length);
    for (let i = 0; i < tags.length; i++) {
      const v = tags[i];
      if (!(Number.isInteger(v) && v >= 0 && v < count)) {
        return fail(`${what}: ${surfaceAttr} (surface) value ${v} at vertex ${i} is not below its featureCount ${count}`);
      }
      surfaces[i] = v;
    }
  }

  // CESIUM_primitive_outline: line pairs indexing the decoded vertices.
  let outlineIndices = null;
  const outline = prim.extensions && prim.extensions.CESIUM_primitive_outline;
  if (outline) {
    const arr = readAccessor(json, bin, outline.indices, `${what} CESIUM_primitive_outline`);
    if (!arr.ok) return arr;
    if (arr.value.length % 2 !== 0) return fail(`${what} CESIUM_primitive_outline: ${arr.value.length} indices is not a multiple of 2`);
    outlineIndices = Uint32Array.from(arr.value);
    for (let i = 0; i < outlineIndices.length; i++) {
      if (outlineIndices[i] >= vertexCount) return fail(`${what} CESIUM_primitive_outline: index ${outlineIndices[i]} ≥ vertex count ${vertexCount}`);
    }
  }

  return ok({ data, indices, vertexCount, surfaces, outlineIndices });
}

// A tree tile (docs/tile-format.md "Trees"): every instancing node's primitive
// expanded per instance (instancing.js), merged into one drawn like a building tile.
function parseInstanced(json, bin, instanced, options, name, warnings) {
  const parts = [];
  let featureCount = 0;
  let tableIndex = null;
  let first = null;
  for (const entry of instanced) {
    const prim = json.meshes?.[entry.mesh]?.primitives?.[0];
    const what = `${name} mesh ${entry.mesh} primitive 0`;
    if (!prim) return fail(`${what}: missing (node ${entry.node} instances it)`);
    first = first || prim;
    const read = readTrianglePrimitive(json, bin, prim, options, what, warnings);
    if (!read.ok) return read;
    const g = read.value;
    if (!g.data.NORMAL) return fail(`${what}: an instanced primitive needs NORMAL`);
    const inst = readInstances(json, bin, entry, `${name} node ${entry.node}`);
    if (!inst.ok) return inst;
    const set = entry.features?.featureIds?.[0];
    if (!set || !Number.isInteger(set.featureCount)) return fail(`${name} node ${entry.node}: EXT_instance_features featureIds[0].featureCount missing`);
    featureCount += set.featureCount;
    if (set.propertyTable !== undefined) tableIndex = set.propertyTable;
    parts.push(expandInstances({ positions: g.data.POSITION, normals: g.data.NORMAL, surfaces: g.surfaces, indices: g.indices,
      outline: g.outlineIndices }, inst.value));
  }
  const m = concatParts(parts);
  const data = { POSITION: m.positions, NORMAL: m.normals, _FEATURE_ID_0: m.featureIds };
  return finishTile(json, bin, name, first, `${name} instanced meshes`,
    { data, indices: m.indices, vertexCount: m.vertexCount, surfaces: m.surfaces, outlineIndices: m.outline, instanced: true },
    {}, featureCount, tableIndex, warnings);
}

// MERIAN_shadow_volume on the primitive (docs/tile-format.md "Shadow volumes"): the
// volume derived from the decoded primitive (shadow_volume.js), or null without it.
function readShadowVolume(prim, data, indices, what) {
  const ext = prim.extensions?.MERIAN_shadow_volume;
  if (!ext) return ok(null);
  if (ext.version !== 2) return fail(`${what} MERIAN_shadow_volume: version 2 expected (the volume is derived from the primitive)`);
  if (!data.NORMAL || !data._FEATURE_ID_0) return fail(`${what} MERIAN_shadow_volume: the primitive needs NORMAL and _FEATURE_ID_0`);
  return ok(deriveShadowVolume({ positions: data.POSITION, normals: data.NORMAL, featureIds: data._FEATURE_ID_0, indices }));
}

// The geometry of one triangle primitive, Draco-compressed or plain (the main primitive and
// the shadow volume alike): Result<{data: {semantic: Float32Array}, indices, vertexCount}>.
// semantics: {semantic: components}. Semantics missing from prim.attributes are skipped,
// or a failure when `required`. `requireDraco` refuses a primitive without Draco.
function readPrimitiveGeometry(json, bin, prim, semantics, { draco, requireDraco = false, required = false }, what) {
  const attrs = prim.attributes || {};
  const present = [];
  for (const semantic of Object.keys(semantics)) {
    if (attrs[semantic] !== undefined) present.push(semantic);
    else if (required) return fail(`${what}: no ${semantic} attribute`);
  }
  let vertexCount;
  let indices;
  const data = {};
  const dracoExt = prim.extensions && prim.extensions.KHR_draco_mesh_compression;
  if (dracoExt) {
    const view = bufferViewBytes(json, bin, dracoExt.bufferView, `${what} KHR_draco_mesh_compression`);
    if (!view.ok) return view;
    const ids = {};
    for (const semantic of present) {
      const id = dracoExt.attributes && dracoExt.attributes[semantic];
      if (!Number.isInteger(id)) return fail(`${what}: ${semantic} has no Draco attribute id`);
      ids[semantic] = id;
    }
    const decoded = decodeDracoMesh(draco, view.value.bytes, ids, what);
    if (!decoded.ok) return decoded;
    vertexCount = decoded.value.vertexCount;
    indices = decoded.value.indices;
    for (const [semantic, { data: arr, components }] of Object.entries(decoded.value.attributes)) {
      if (components !== semantics[semantic]) return fail(`${what}: Draco ${semantic} has ${components} components, expected ${semantics[semantic]}`);
      data[semantic] = arr;
    }
  } else {
    if (requireDraco) return fail(`${what}: not Draco-compressed`);
    for (const semantic of present) {
      const arr = readAccessor(json, bin, attrs[semantic], `${what} ${semantic}`);
      if (!arr.ok) return arr;
      data[semantic] = arr.value instanceof Float32Array ? arr.value : Float32Array.from(arr.value);
    }
    if (!data.POSITION) return fail(`${what}: no POSITION attribute`);
    vertexCount = data.POSITION.length / 3;
    if (prim.indices !== undefined) {
      const idx = readAccessor(json, bin, prim.indices, `${what} indices`);
      if (!idx.ok) return idx;
      indices = Uint32Array.from(idx.value);
    } else {
      indices = Uint32Array.from({ length: vertexCount }, (_, i) => i);
    }
  }
  for (const semantic of Object.keys(data)) {
    const expected = vertexCount * semantics[semantic];
    if (data[semantic].length !== expected) return fail(`${what}: ${semantic} has ${data[semantic].length} values, expected ${expected}`);
  }
  if (indices.length % 3 !== 0) return fail(`${what}: ${indices.length} triangle indices is not a multiple of 3`);
  for (let i = 0; i < indices.length; i++) {
    if (indices[i] >= vertexCount) return fail(`${what}: triangle index ${indices[i]} ≥ vertex count ${vertexCount}`);
  }
  return ok({ data, indices, vertexCount });
}

function computeBounds(p) {
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < p.length; i += 3) {
    for (let c = 0; c < 3; c++) {
      if (p[i + c] < min[c]) min[c] = p[i + c];
      if (p[i + c] > max[c]) max[c] = p[i + c];
    }
  }
  return { min, max };
}

// One row of the property table as a plain object (for the picking panel).
export function featureProperties(content, featureId) {
  const table = content && content.propertyTable;
  if (!table || !Number.isInteger(featureId) || featureId < 0 || featureId >= table.count) return null;
  const row = {};
  for (const [key, values] of Object.entries(table.properties)) row[key] = values[featureId];
  return row;
}
