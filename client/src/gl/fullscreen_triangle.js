// The shared full-screen triangle: shaders/fullscreen.vert makes its corners from
// gl_VertexID, so it needs only an empty vertex array object (one per context).
const vaos = new WeakMap();

export function drawFullscreenTriangle(gl) {
  let vao = vaos.get(gl);
  if (!vao) {
    vao = gl.createVertexArray();
    vaos.set(gl, vao);
  }
  gl.bindVertexArray(vao);
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  gl.bindVertexArray(null);
}
