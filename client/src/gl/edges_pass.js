// "edges" passes: the strokes of every principal edge of every drawable
// (MERIAN_npr_edges, upload.js), passes.json "strokes": `vertices` per stroke,
// ceil(style `count`) strokes per edge, at most `max`, drawn without instancing
// (shaders/strokes.vert reads the edge's record from the drawable's texture by
// gl_VertexID). Twin of the "edges" branch in pass_runner.cpp.
import { Pass } from './pass.js';
import { setUniform, styleLookup } from './program.js';

export class EdgesPass extends Pass {
  constructor(gl, desc, sources, targets, images) {
    super(gl, desc, sources, targets, images);
    this.records = gl.getUniformLocation(this.program.program, 'u_edge_records');
  }

  render(frame) {
    const gl = this.gl;
    if (!this.begin(frame)) return;
    const { vertices, count, max } = this.desc.strokes;
    const c = styleLookup(frame.style, count) ?? 0;
    if (typeof c !== 'number') throw new Error(`pass ${this.desc.name}: style field '${count}' is not a number`);
    const perEdge = vertices * Math.min(max, Math.max(0, Math.ceil(c)));
    if (!perEdge) return;
    const unit = this.program.samplers.length + this.textures.length;
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.uniform1i(this.records, unit);
    const perDrawable = this.program.uniforms.filter((u) => 'drawable' in u.source);
    gl.bindVertexArray(null);
    frame.drawables.forEach((d, index) => {
      if (!d || !d.edgeTexture || !d.edgeCount) return;
      for (const u of perDrawable) setUniform(gl, u, frame, { ...d, index });
      gl.bindTexture(gl.TEXTURE_2D, d.edgeTexture);
      gl.drawArrays(gl.TRIANGLES, 0, perEdge * d.edgeCount);
    });
    gl.activeTexture(gl.TEXTURE0);
  }
}
