// EXT_mesh_gpu_instancing (docs/tile-format.md "Trees"): a tree tile holds one
// prototype mesh per kind, each drawn by a node whose instances carry
// TRANSLATION, ROTATION (unit quaternion xyzw), SCALE and, through
// EXT_instance_features, _FEATURE_ID_0 (the tree's row). The viewer draws such a
// tile as one mesh with every instance expanded, so that the edge records, the
// shadow volume and picking follow exactly as for buildings; the C++ twin is
// expand_instances in tiler/src/tiles/tile_reader.cpp. No GL; runs in node.
import { ok, fail } from './result.js';
import { readAccessor } from './buffers.js';

// The nodes that instance a mesh: [{node, mesh, extension}] (empty for other tiles).
export function instancingNodes(json) {
  const out = [];
  (json.nodes || []).forEach((node, i) => {
    const ext = node && node.extensions && node.extensions.EXT_mesh_gpu_instancing;
    if (ext && Number.isInteger(node.mesh)) out.push({ node: i, mesh: node.mesh, extension: ext, features: node.extensions.EXT_instance_features || null });
  });
  return out;
}

// The instance attributes of one node: Result<{translation, rotation, scale, featureIds, count}>.
export function readInstances(json, bin, entry, what) {
  const attrs = entry.extension.attributes || {};
  const comps = { TRANSLATION: 3, ROTATION: 4, SCALE: 3, _FEATURE_ID_0: 1 };
  const out = {};
  let count = null;
  for (const [name, n] of Object.entries(comps)) {
    if (attrs[name] === undefined) return fail(`${what} EXT_mesh_gpu_instancing: no ${name}`);
    const arr = readAccessor(json, bin, attrs[name], `${what} EXT_mesh_gpu_instancing ${name}`);
    if (!arr.ok) return arr;
    const values = arr.value instanceof Float32Array ? arr.value : Float32Array.from(arr.value);
    if (values.length % n !== 0) return fail(`${what} EXT_mesh_gpu_instancing ${name}: not ${n} components`);
    if (count === null) count = values.length / n;
    else if (values.length / n !== count) return fail(`${what} EXT_mesh_gpu_instancing: ${name} has ${values.length / n} instances, expected ${count}`);
    out[name] = values;
  }
  return ok({ translation: out.TRANSLATION, rotation: out.ROTATION, scale: out.SCALE, featureIds: out._FEATURE_ID_0, count });
}

// One primitive's geometry copied once per instance: positions by T · R · S,
// normals by R · S⁻¹ (renormalised), every vertex of a copy with the instance's
// feature id; triangles, outline pairs and surface tags repeated per copy.
// prim: {positions, normals, surfaces|null, indices, outline|null}.
export function expandInstances(prim, inst) {
  const nv = prim.positions.length / 3;
  const n = inst.count;
  const positions = new Float32Array(3 * nv * n);
  const normals = new Float32Array(3 * nv * n);
  const featureIds = new Float32Array(nv * n);
  const surfaces = prim.surfaces ? new Uint8Array(nv * n) : null;
  const indices = new Uint32Array(prim.indices.length * n);
  const outline = prim.outline ? new Uint32Array(prim.outline.length * n) : null;
  for (let i = 0; i < n; i++) {
    const [qx, qy, qz, qw] = inst.rotation.subarray(4 * i, 4 * i + 4);
    const R = [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw),
      2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw),
      2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)];
    const S = inst.scale.subarray(3 * i, 3 * i + 3);
    const T = inst.translation.subarray(3 * i, 3 * i + 3);
    const base = i * nv;
    for (let v = 0; v < nv; v++) {
      const a0 = prim.positions[3 * v] * S[0], a1 = prim.positions[3 * v + 1] * S[1], a2 = prim.positions[3 * v + 2] * S[2];
      const b0 = prim.normals[3 * v] / S[0], b1 = prim.normals[3 * v + 1] / S[1], b2 = prim.normals[3 * v + 2] / S[2];
      const o = 3 * (base + v);
      // in doubles, in the order tile_reader.cpp computes them: both readers give the same floats
      let len = 0;
      const c = [0, 0, 0];
      for (let k = 0; k < 3; k++) {
        positions[o + k] = R[3 * k] * a0 + R[3 * k + 1] * a1 + R[3 * k + 2] * a2 + T[k];
        c[k] = R[3 * k] * b0 + R[3 * k + 1] * b1 + R[3 * k + 2] * b2;
        len += c[k] * c[k];
      }
      len = len > 0 ? Math.sqrt(len) : 1;
      for (let k = 0; k < 3; k++) normals[o + k] = c[k] / len;
      featureIds[base + v] = inst.featureIds[i];
      if (surfaces) surfaces[base + v] = prim.surfaces[v];
    }
    for (let k = 0; k < prim.indices.length; k++) indices[i * prim.indices.length + k] = base + prim.indices[k];
    if (outline) for (let k = 0; k < prim.outline.length; k++) outline[i * prim.outline.length + k] = base + prim.outline[k];
  }
  return { positions, normals, featureIds, surfaces, indices, outline, vertexCount: nv * n };
}

// Concatenates expanded parts (expandInstances' values) into one.
export function concatParts(parts) {
  const sum = (f) => parts.reduce((n, p) => n + (p[f] ? p[f].length : 0), 0);
  const out = {
    positions: new Float32Array(sum('positions')), normals: new Float32Array(sum('normals')),
    featureIds: new Float32Array(sum('featureIds')), indices: new Uint32Array(sum('indices')),
    surfaces: parts.every((p) => p.surfaces) ? new Uint8Array(sum('surfaces')) : null,
    outline: parts.every((p) => p.outline) ? new Uint32Array(sum('outline')) : null, vertexCount: 0,
  };
  let o = { p: 0, i: 0, l: 0 };
  for (const p of parts) {
    out.positions.set(p.positions, 3 * o.p);
    out.normals.set(p.normals, 3 * o.p);
    out.featureIds.set(p.featureIds, o.p);
    if (out.surfaces) out.surfaces.set(p.surfaces, o.p);
    for (let k = 0; k < p.indices.length; k++) out.indices[o.i + k] = o.p + p.indices[k];
    if (out.outline) for (let k = 0; k < p.outline.length; k++) out.outline[o.l + k] = o.p + p.outline[k];
    o = { p: o.p + p.vertexCount, i: o.i + p.indices.length, l: o.l + (p.outline ? p.outline.length : 0) };
  }
  out.vertexCount = o.p;
  return out;
}
