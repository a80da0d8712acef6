// Upload of a decoded primitive (client/src/core/glb.js parseGlb output) into the
// drawable format of README.md: attribute locations 0 position, 1 normal, 2 feature id.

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
  const ibo = gl.createBuffer();
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ibo);
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, prim.indices instanceof Uint32Array ? prim.indices : Uint32Array.from(prim.indices), gl.STATIC_DRAW);
  buffers.push(ibo);
  gl.bindVertexArray(null);
  gl.bindBuffer(gl.ARRAY_BUFFER, null);
  const identity = Float64Array.from([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
  return {
    id,
    vao,
    count: prim.indices.length,
    indexType: gl.UNSIGNED_INT,
    modelMatrix: matrix ? Float64Array.from(matrix) : identity,
    buffers,
    byteLength: n * 28 + prim.indices.length * 4,
  };
}

export function disposeDrawable(gl, d) {
  if (!d) return;
  if (d.vao) gl.deleteVertexArray(d.vao);
  for (const b of d.buffers || []) gl.deleteBuffer(b);
  d.vao = null;
  d.buffers = [];
  d.count = 0;
}
