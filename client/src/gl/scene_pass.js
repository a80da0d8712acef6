// "scene" passes: draw every drawable with per-drawable uniforms (the G-buffer).
import { Pass } from './pass.js';
import { setUniform } from './program.js';

export class ScenePass extends Pass {
  render(frame) {
    const gl = this.gl;
    if (!this.begin(frame)) return;
    const perDrawable = this.program.uniforms.filter((u) => 'drawable' in u.source);
    frame.drawables.forEach((d, index) => {
      if (!d || !d.vao || !d.count) return;
      for (const u of perDrawable) setUniform(gl, u, frame, { ...d, index });
      gl.bindVertexArray(d.vao);
      gl.drawElements(gl.TRIANGLES, d.count, d.indexType ?? gl.UNSIGNED_INT, 0);
    });
    gl.bindVertexArray(null);
  }
}
