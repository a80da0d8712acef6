// Upload of a decoded primitive (client/src/core/glb.js parseGlb output) into the
// drawable format of README.md: attribute locations 0 position, 1 normal, 2 feature id,
// 3 style colour and 4 style flags (RGBA8 normalized; style/feature_attributes.js; the
// constants (0, 0, 0, 0) and (1, 0, 0, 0) — palette, shown — without a feature style),
// 5 surface tag (float; zeros without tags), 6 and 7 the façade parameters (core/facades.js:
// 8 floats per vertex, one buffer; the GL default (0, 0, 0, 1) — no floors — without them).
import { featureAttributes } from '../style/feature_attributes.js';

export function uploadPrimitive(gl, prim, { id = 0, matrix = null } = {}) {
  const n = prim.positions ? prim.positions.length / 3 : 0;
  if (!n || !Number.isInteger(n)) throw new Error('primitive: positions missing or not xyz');
  if (!prim.normals || prim.normals.length !== n * 3) throw new Error('primitive: normals missing or of the wrong length');
  if (!prim.indices || prim.indices.length % 3 !== 0) throw new Error('primitive: indices missing or not triangles');
  const fids = prim.featureIds ? Float32Array.from(prim.featureIds) : new Float32Array(n);
  if (fids.length !== n) throw new Error('primitive: feature ids of the wrong length');
  const vao = gl.createVertexArray();
  gl.bindVertexArray(vao);
  const buffers = [];
  const attrib = (location, data, size) => {
    const b = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, b);
    gl.bufferData(gl.ARRAY_BUFFER, data instanceof Float32Array ? data : Float32Array.from(data), gl.STATIC_DRAW);
    gl.enableVertexAttribArray(location);
    gl.vertexAttribPointer(location, size, gl.FLOAT, false, 0, 0);
    buffers.push(b);
  };
  attrib(0, prim.positions, 3);
  attrib(1, prim.normals, 3);
  attrib(2, fids, 1);
  // location 5: the surface tag (docs/rendering.md "Ground features"), zeros without tags
  attrib(5, prim.surfaces && prim.surfaces.length === n ? Float32Array.from(prim.surfaces) : new Float32Array(n), 1);
  // locations 6, 7: the façade parameters (docs/tile-format.md "Façades")
  const facade = prim.facades && prim.facades.vertex.length === 8 * n ? prim.facades.vertex : null;
  if (facade) {
    const b = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, b);
    gl.bufferData(gl.ARRAY_BUFFER, facade, gl.STATIC_DRAW);
    for (const k of [0, 1]) {
      gl.enableVertexAttribArray(6 + k);
      gl.vertexAttribPointer(6 + k, 4, gl.FLOAT, false, 32, 16 * k);
    }
    buffers.push(b);
  }
  const ibo = gl.createBuffer();
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ibo);
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, prim.indices instanceof Uint32Array ? prim.indices : Uint32Array.from(prim.indices), gl.STATIC_DRAW);
  buffers.push(ibo);
  gl.bindVertexArray(null);
  gl.bindBuffer(gl.ARRAY_BUFFER, null);
  const edges = prim.nprEdges ? uploadEdges(gl, prim.positions, prim.nprEdges) : null;
  const identity = Float64Array.from([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
  // the tile's MERIAN_shadow_volume mesh (glb.js shadowVolume), drawn by passes with
  // "geometry": "shadow_volume"; same frame and matrix as the mesh
  const shadow = prim.shadowVolume && prim.shadowVolume.indices.length
    ? uploadPrimitive(gl, { ...prim.shadowVolume, shadowVolume: null }, { id, matrix })
    : null;
  return {
    shadow,
    id,
    vao,
    content: prim,        // kept for styleDrawable: a new feature style re-derives locations 3 and 4
    styleKey: undefined,  // the feature style the style buffers hold
    styleBuffers: null,
    count: prim.indices.length,
    indexType: gl.UNSIGNED_INT,
    modelMatrix: matrix ? Float64Array.from(matrix) : identity,
    buffers,
    edgeTexture: edges ? edges.texture : null,
    edgeCount: edges ? edges.count : 0,
    // per building: box and floor height (core/facades.js) for the façade level of detail
    facadeFeatures: prim.facades ? prim.facades.features : null,
    // the façade levels last drawn (core/facade_lod.js), the hysteresis' state: an object
    // of its own, so that the per-pass copies of the drawable ({...d, index}) share it
    facadeState: { levels: null },
    byteLength: n * (facade ? 68 : 36) + prim.indices.length * 4 + (edges ? edges.byteLength : 0) + (shadow ? shadow.byteLength : 0),
  };
}

// MERIAN_npr_edges (core/npr_edges.js, or {endpoints} for synthetic scenes) as the
// RGBA32F texture "edges" passes read by gl_VertexID (shaders/strokes.vert): 4 texels
// per edge, EDGES_PER_ROW edges per row — (p0, info) (p1, 0) (normal A, 0) (normal B, 0);
// the layout of edge_records() in server/src/render/pass_runner.cpp.
export const EDGES_PER_ROW = 1024;

function uploadEdges(gl, positions, e) {
  if (!e.count) return null;
  const width = 4 * Math.min(e.count, EDGES_PER_ROW);
  const height = Math.ceil(e.count / EDGES_PER_ROW);
  const data = new Float32Array(4 * width * height);
  for (let i = 0; i < e.count; i++) {
    const o = 16 * i;
    for (let k = 0; k < 2; k++) {
      for (let c = 0; c < 3; c++) {
        data[o + 4 * k + c] = e.endpoints ? e.endpoints[6 * i + 3 * k + c] : positions[3 * e.lines[2 * i + k] + c];
      }
    }
    for (let k = 0; k < 2; k++) for (let c = 0; c < 3; c++) data[o + 8 + 4 * k + c] = e.normals[6 * i + 3 * k + c];
    data[o + 3] = e.info[i];
  }
  const texture = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, texture);
  gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, width, height);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
  gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, width, height, gl.RGBA, gl.FLOAT, data);
  for (const p of [gl.TEXTURE_MIN_FILTER, gl.TEXTURE_MAG_FILTER]) gl.texParameteri(gl.TEXTURE_2D, p, gl.NEAREST);
  gl.bindTexture(gl.TEXTURE_2D, null);
  return { texture, count: e.count, byteLength: data.byteLength };
}

// Derives locations 3 and 4 of d from a compiled feature style (null: none, the
// constants apply), remembering `key`. Returns the evaluation failures (featureAttributes).
export function styleDrawable(gl, d, compiled, key) {
  d.styleKey = key;
  if (!d.vao) return [];
  gl.bindVertexArray(d.vao);
  let errors = [];
  if (!compiled) {
    gl.disableVertexAttribArray(3);
    gl.disableVertexAttribArray(4);
  } else {
    const a = featureAttributes(d.content, compiled);
    if (!d.styleBuffers) {
      d.styleBuffers = [gl.createBuffer(), gl.createBuffer()];
      d.buffers.push(...d.styleBuffers);
      d.byteLength += 2 * a.colours.length;
    }
    [a.colours, a.flags].forEach((data, k) => {
      gl.bindBuffer(gl.ARRAY_BUFFER, d.styleBuffers[k]);
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(3 + k);
      gl.vertexAttribPointer(3 + k, 4, gl.UNSIGNED_BYTE, true, 0, 0);
    });
    errors = a.errors;
  }
  gl.bindVertexArray(null);
  gl.bindBuffer(gl.ARRAY_BUFFER, null);
  return errors;
}

export function disposeDrawable(gl, d) {
  if (!d) return;
  if (d.shadow) disposeDrawable(gl, d.shadow);
  if (d.vao) gl.deleteVertexArray(d.vao);
  if (d.edgeTexture) gl.deleteTexture(d.edgeTexture);
  d.edgeTexture = null;
  d.edgeCount = 0;
  for (const b of d.buffers || []) gl.deleteBuffer(b);
  d.vao = null;
  d.content = null;
  d.styleBuffers = null;
  d.buffers = [];
  d.count = 0;
}
