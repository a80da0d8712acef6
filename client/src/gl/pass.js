// The common pass interface (after three.js postprocessing's Pass): every pass type
// of shaders/passes.json is a small subclass. A pass owns its program and its
// framebuffer; targets belong to the renderer (targets.js).
import { createProgram, setUniform } from './program.js';

export class Pass {
  // desc: one entry of passes.json "passes"; sources: file name → GLSL text.
  constructor(gl, desc, sources, targets) {
    this.gl = gl;
    this.desc = desc;
    this.targets = targets;
    this.program = createProgram(gl, desc, sources);
    this.outputs = desc.outputs;
    this.toScreen = desc.outputs.includes('screen');
    this.fbo = this.toScreen ? null : gl.createFramebuffer();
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

  // Binds framebuffer, clears, sets GL state, inputs and per-frame uniforms.
  begin(frame) {
    const gl = this.gl;
    const d = this.desc;
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, this.fbo);
    this.clear();
    const st = d.state || {};
    if (st.depth_test) gl.enable(gl.DEPTH_TEST); else gl.disable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    gl.depthMask(!!st.depth_write);
    if (st.blend) gl.enable(gl.BLEND); else gl.disable(gl.BLEND);
    const cull = st.cull || 'none';
    if (cull === 'none') gl.disable(gl.CULL_FACE);
    else { gl.enable(gl.CULL_FACE); gl.cullFace(cull === 'back' ? gl.BACK : gl.FRONT); }
    gl.useProgram(this.program.program);
    this.program.samplers.forEach(({ location, target }, unit) => {
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_2D, this.targets.texture(target));
      gl.uniform1i(location, unit);
    });
    for (const u of this.program.uniforms) if (!('drawable' in u.source)) setUniform(gl, u, frame, null);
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
    if (this.desc.depth_stencil) gl.clearBufferfi(gl.DEPTH_STENCIL, 0, c.depth ?? 1, c.stencil ?? 0);
  }

  render(/* frame */) {
    throw new Error(`pass ${this.desc.name}: render() not implemented`);
  }

  dispose() {
    if (this.fbo) this.gl.deleteFramebuffer(this.fbo);
    this.gl.deleteProgram(this.program.program);
  }
}
