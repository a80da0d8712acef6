// A minimal stand-in for client/src/gl (createNprRenderer), served in place of
// the real module by page.route in tests that check the viewer's own logic
// (loading, picking, controls, on-demand rendering) independent of the NPR passes.
// Same interface as client/README.md "What the viewer needs from client/src/gl":
// flat N·L shading by the style's tones, and a feature-id target for picking.
export const STUB_RENDERER_SOURCE = String.raw`
const VS = '#version 300 es\n' +
  'layout(location=0) in vec3 a_pos; layout(location=1) in vec3 a_nrm; layout(location=2) in float a_fid;\n' +
  'uniform mat4 u_mvp; uniform mat4 u_model; out vec3 v_n; flat out uint v_fid;\n' +
  'void main(){ v_n = mat3(u_model) * a_nrm; v_fid = uint(a_fid + 0.5); gl_Position = u_mvp * vec4(a_pos, 1.0); }';
const FS = '#version 300 es\nprecision highp float; precision highp int;\n' +
  'in vec3 v_n; flat in uint v_fid; uniform vec3 u_light; uniform vec3 u_tones[3]; uniform int u_tone_count; uniform uint u_id;\n' +
  'layout(location=0) out vec4 o_color; layout(location=1) out uvec2 o_id;\n' +
  'void main(){ float d = max(dot(normalize(v_n), normalize(u_light)), 0.0);\n' +
  ' int k = u_tone_count == 2 ? (d > 0.4 ? 1 : 0) : (d > 0.6 ? 2 : (d > 0.15 ? 1 : 0));\n' +
  ' o_color = vec4(u_tones[k], 1.0); o_id = uvec2(u_id, v_fid); }';
const BLIT_VS = '#version 300 es\nout vec2 v_uv; void main(){ vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2); v_uv = p; gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0); }';
const BLIT_FS = '#version 300 es\nprecision highp float; in vec2 v_uv; uniform sampler2D u_tex; out vec4 o; void main(){ o = texture(u_tex, v_uv); }';

function program(gl, vs, fs) {
  const p = gl.createProgram();
  for (const [type, src] of [[gl.VERTEX_SHADER, vs], [gl.FRAGMENT_SHADER, fs]]) {
    const s = gl.createShader(type);
    gl.shaderSource(s, src); gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
    gl.attachShader(p, s);
  }
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(p));
  return p;
}

export async function createNprRenderer(gl, { style }) {
  let st = style;
  const prog = program(gl, VS, FS);
  const blit = program(gl, BLIT_VS, BLIT_FS);
  let fbo = null, color = null, ids = null, depth = null, w = 0, h = 0;
  const resize = (width, height) => {
    if (width === w && height === h) return;
    w = width; h = height;
    for (const t of [color, ids]) if (t) gl.deleteTexture(t);
    if (depth) gl.deleteRenderbuffer(depth);
    if (fbo) gl.deleteFramebuffer(fbo);
    fbo = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
    color = gl.createTexture(); gl.bindTexture(gl.TEXTURE_2D, color);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, w, h);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, color, 0);
    ids = gl.createTexture(); gl.bindTexture(gl.TEXTURE_2D, ids);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RG32UI, w, h);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT1, gl.TEXTURE_2D, ids, 0);
    depth = gl.createRenderbuffer(); gl.bindRenderbuffer(gl.RENDERBUFFER, depth);
    gl.renderbufferStorage(gl.RENDERBUFFER, gl.DEPTH24_STENCIL8, w, h);
    gl.framebufferRenderbuffer(gl.FRAMEBUFFER, gl.DEPTH_STENCIL_ATTACHMENT, gl.RENDERBUFFER, depth);
  };
  const mul = (a, b) => { const o = new Float32Array(16); for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) { let s = 0; for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k]; o[c * 4 + r] = s; } return o; };
  return {
    createDrawable({ id, content, matrix }) {
      const vao = gl.createVertexArray(); gl.bindVertexArray(vao);
      const bufs = [];
      const attr = (loc, data, size) => { const b = gl.createBuffer(); bufs.push(b); gl.bindBuffer(gl.ARRAY_BUFFER, b); gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW); gl.enableVertexAttribArray(loc); gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 0, 0); };
      attr(0, content.positions, 3);
      attr(1, content.normals || new Float32Array(content.vertexCount * 3), 3);
      attr(2, content.featureIds || new Float32Array(content.vertexCount), 1);
      const ib = gl.createBuffer(); bufs.push(ib);
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ib); gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, content.indices, gl.STATIC_DRAW);
      gl.bindVertexArray(null);
      return { id, vao, bufs, count: content.indices.length, matrix };
    },
    disposeDrawable(d) { gl.deleteVertexArray(d.vao); for (const b of d.bufs) gl.deleteBuffer(b); },
    setStyle(s) { st = s; },
    render({ camera, drawables, width, height }) {
      resize(width, height);
      gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
      gl.drawBuffers([gl.COLOR_ATTACHMENT0, gl.COLOR_ATTACHMENT1]);
      gl.viewport(0, 0, w, h);
      const sky = st.background.sky;
      gl.clearBufferfv(gl.COLOR, 0, [sky[0], sky[1], sky[2], 1]);
      gl.clearBufferuiv(gl.COLOR, 1, [4294967295, 0, 0, 0]);
      gl.clearBufferfi(gl.DEPTH_STENCIL, 0, 1, 0);
      gl.enable(gl.DEPTH_TEST);
      gl.useProgram(prog);
      const tones = st.tones.colors;
      gl.uniform3fv(gl.getUniformLocation(prog, 'u_tones'), new Float32Array([...tones.flat(), ...new Array((3 - tones.length) * 3).fill(0)]));
      gl.uniform1i(gl.getUniformLocation(prog, 'u_tone_count'), tones.length);
      gl.uniform3fv(gl.getUniformLocation(prog, 'u_light'), st.light.direction);
      const vp = mul(camera.projection, camera.view);
      for (const d of drawables) {
        // Precision: the stub multiplies in doubles-as-floats; fine for tests near the origin.
        gl.uniformMatrix4fv(gl.getUniformLocation(prog, 'u_mvp'), false, mul(vp, d.matrix));
        gl.uniformMatrix4fv(gl.getUniformLocation(prog, 'u_model'), false, new Float32Array(d.matrix));
        gl.uniform1ui(gl.getUniformLocation(prog, 'u_id'), d.id);
        gl.bindVertexArray(d.vao);
        gl.drawElements(gl.TRIANGLES, d.count, gl.UNSIGNED_INT, 0);
      }
      gl.bindVertexArray(null);
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      gl.disable(gl.DEPTH_TEST);
      gl.viewport(0, 0, w, h);
      gl.useProgram(blit);
      gl.activeTexture(gl.TEXTURE0); gl.bindTexture(gl.TEXTURE_2D, color);
      gl.uniform1i(gl.getUniformLocation(blit, 'u_tex'), 0);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
    },
    readFeatureId(x, y) {
      if (!fbo || x < 0 || y < 0 || x >= w || y >= h) return null;
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, fbo);
      gl.readBuffer(gl.COLOR_ATTACHMENT1);
      const px = new Uint32Array(4);
      gl.readPixels(x, h - 1 - y, 1, 1, gl.RGBA_INTEGER, gl.UNSIGNED_INT, px);
      gl.bindFramebuffer(gl.READ_FRAMEBUFFER, null);
      return px[0] === 4294967295 ? null : { drawableId: px[0], featureId: px[1] };
    },
  };
}
`;
