// "edges" passes: one instance per principal edge of every drawable
// (MERIAN_npr_edges, upload.js), vertices_per_instance vertices each — the
// stylized strokes. Twin of the "edges" branch in pass_runner.cpp.
import { Pass } from './pass.js';
import { setUniform } from './program.js';

export class EdgesPass extends Pass {
  render(frame) {
    const gl = this.gl;
    if (!this.begin(frame)) return;
    const n = this.desc.vertices_per_instance;
    const perDrawable = this.program.uniforms.filter((u) => 'drawable' in u.source);
    frame.drawables.forEach((d, index) => {
      if (!d || !d.edgeVao || !d.edgeCount) return;
      for (const u of perDrawable) setUniform(gl, u, frame, { ...d, index });
      gl.bindVertexArray(d.edgeVao);
      gl.drawArraysInstanced(gl.TRIANGLES, 0, n, d.edgeCount);
    });
    gl.bindVertexArray(null);
  }
}
