// The common pass interface (after three.js postprocessing's Pass): every pass type
// of shaders/passes.json is a small subclass. A pass owns its program and its
// framebuffer; targets belong to the renderer (targets.js).
import { createProgram, setUniform, styleLookup } from './program.js';

export class Pass {
  // desc: one entry of passes.json "passes"; sources: file name → GLSL text.
  constructor(gl, desc, sources, targets, images = {}) {
    this.gl = gl;
    this.desc = desc;
    this.targets = targets;
    this.program = createProgram(gl, desc, sources);
    this.outputs = desc.outputs;
    this.toScreen = desc.outputs.includes('screen');
    this.fbo = this.toScreen ? null : gl.createFramebuffer();
    // passes.json "textures": sampler → image file, uploaded once (RGBA8, read with texelFetch).
    this.textures = Object.entries(desc.textures || {}).map(([name, file]) => {
      const img = images && images[file];
      if (!img) throw new Error(`pass ${desc.name}: texture ${file} not loaded`);
      const tex = gl.createTexture();
      gl.bindTexture(gl.TEXTURE_2D, tex);
      gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, img.width, img.height);
      gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
      gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, img.width, img.height, gl.RGBA, gl.UNSIGNED_BYTE, img.data);
      for (const p of [gl.TEXTURE_MIN_FILTER, gl.TEXTURE_MAG_FILTER]) gl.texParameteri(gl.TEXTURE_2D, p, gl.NEAREST);
      gl.bindTexture(gl.TEXTURE_2D, null);
      return { location: gl.getUniformLocation(this.program.program, name), texture: tex };
    });
  }

  // passes.json "skip_unless": a style number; 0 or absent (a style without a `shadows`
  // block draws no shadows) switches the pass off (its outputs stay cleared).
  skipped(frame) {
    const path = this.desc.skip_unless;
    if (!path) return false;
    const v = styleLookup(frame.style, path);
    if (v === undefined) return true;
    if (typeof v !== 'number') throw new Error(`pass ${this.desc.name}: style field '${path}' is not a number`);
    return v === 0;
  }

  // Re-attaches the (re-created) targets after a resize.
  setSize() {
    if (this.toScreen) return;
    const gl = this.gl;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.fbo);
    const bufs = this.outputs.map((name, i) => {
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0 + i, gl.TEXTURE_2D, this.targets.texture(name), 0);
      return gl.COLOR_ATTACHMENT0 + i;
    });
    if (this.desc.depth_stencil) {
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_STENCIL_ATTACHMENT, gl.TEXTURE_2D, this.targets.texture(this.desc.depth_stencil), 0);
    }
    gl.drawBuffers(bufs);
    const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    if (status !== gl.FRAMEBUFFER_COMPLETE) throw new Error(`pass ${this.desc.name}: framebuffer incomplete (0x${status.toString(16)})`);
  }

  // Binds framebuffer, clears, sets GL state, inputs and per-frame uniforms;
  // false when the style switches the pass off (skip_unless).
  begin(frame) {
    const gl = this.gl;
    const d = this.desc;
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, this.fbo);
    this.clear();
    if (this.skipped(frame)) return false;
    const st = d.state || {};
    if (st.depth_test) gl.enable(gl.DEPTH_TEST); else gl.disable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    gl.depthMask(!!st.depth_write);
    if (st.blend) gl.enable(gl.BLEND); else gl.disable(gl.BLEND);
    gl.blendFunc(gl.ONE, gl.ONE_MINUS_SRC_ALPHA); // "blend": premultiplied-alpha over
    const cw = st.color_write ?? true;
    gl.colorMask(cw, cw, cw, cw);
    if (st.stencil) {
      // passes.json state.stencil: func against ref; ops when the depth test fails (z-fail)
      const op = (o) => ({ incr_wrap: gl.INCR_WRAP, decr_wrap: gl.DECR_WRAP }[o] ?? gl.KEEP);
      const func = { equal: gl.EQUAL, notequal: gl.NOTEQUAL }[st.stencil.func] ?? gl.ALWAYS;
      gl.enable(gl.STENCIL_TEST);
      gl.stencilFunc(func, st.stencil.ref ?? 0, 0xff);
      gl.stencilMask(0xff);
      gl.stencilOpSeparate(gl.BACK, gl.KEEP, op(st.stencil.back_zfail), gl.KEEP);
      gl.stencilOpSeparate(gl.FRONT, gl.KEEP, op(st.stencil.front_zfail), gl.KEEP);
    } else {
      gl.disable(gl.STENCIL_TEST);
    }
    const cull = st.cull || 'none';
    if (cull === 'none') gl.disable(gl.CULL_FACE);
    else { gl.enable(gl.CULL_FACE); gl.cullFace(cull === 'back' ? gl.BACK : gl.FRONT); }
    gl.useProgram(this.program.program);
    this.program.samplers.forEach(({ location, target }, unit) => {
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_2D, this.targets.texture(target));
      gl.uniform1i(location, unit);
    });
    this.textures.forEach(({ location, texture }, i) => {
      gl.activeTexture(gl.TEXTURE0 + this.program.samplers.length + i);
      gl.bindTexture(gl.TEXTURE_2D, texture);
      gl.uniform1i(location, this.program.samplers.length + i);
    });
    for (const u of this.program.uniforms) if (!('drawable' in u.source)) setUniform(gl, u, frame, null);
    return true;
  }

  clear() {
    const c = this.desc.clear;
    if (!c) return;
    const gl = this.gl;
    gl.depthMask(true);
    gl.colorMask(true, true, true, true);
    this.outputs.forEach((name, i) => {
      if (!(name in c)) return;
      const v = [0, 0, 0, 0].map((z, k) => (c[name][k] ?? z));
      if (name !== 'screen' && this.targets.isInteger(name)) gl.clearBufferuiv(gl.COLOR, i, Uint32Array.from(v));
      else gl.clearBufferfv(gl.COLOR, i, Float32Array.from(v));
    });
    // Depth/stencil only when the pass clears them: a later pass may test against the G-buffer's depth.
    if (this.desc.depth_stencil && ('depth' in c || 'stencil' in c)) gl.clearBufferfi(gl.DEPTH_STENCIL, 0, c.depth ?? 1, c.stencil ?? 0);
  }

  render(/* frame */) {
    throw new Error(`pass ${this.desc.name}: render() not implemented`);
  }

  dispose() {
    if (this.fbo) this.gl.deleteFramebuffer(this.fbo);
    this.gl.deleteProgram(this.program.program);
    for (const t of this.textures) this.gl.deleteTexture(t.texture);
  }
}
