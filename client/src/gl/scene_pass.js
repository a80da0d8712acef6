// "scene" passes: draw every drawable with per-drawable uniforms (the G-buffer).
import { Pass } from './pass.js';
import { setUniform } from './program.js';

export class ScenePass extends Pass {
  render(frame) {
    const gl = this.gl;
    if (!this.begin(frame)) return;
    const perDrawable = this.program.uniforms.filter((u) => 'drawable' in u.source);
    // passes.json "geometry": the drawable's mesh, or its MERIAN_shadow_volume mesh
    const shadow = this.desc.geometry === 'shadow_volume';
    frame.drawables.forEach((d, index) => {
      const g = shadow ? d && d.shadow : d;
      if (!g || !g.vao || !g.count) return;
      for (const u of perDrawable) setUniform(gl, u, frame, { ...d, index });
      gl.bindVertexArray(g.vao);
      gl.drawElements(gl.TRIANGLES, g.count, g.indexType ?? gl.UNSIGNED_INT, 0);
    });
    gl.bindVertexArray(null);
  }
}
