// createNprRenderer: runs shaders/passes.json in WebGL2 — the twin of
// server/src/render/pass_runner.cpp. Pass types map to pass files; the graph
// (targets, order, inputs, state, uniforms) is read, never written here.
import { Targets } from './targets.js';
import { ScenePass } from './scene_pass.js';
import { FullscreenPass } from './fullscreen_pass.js';
import { EdgesPass } from './edges_pass.js';
import { validateStyle } from './style.js';
import { uploadPrimitive, disposeDrawable, styleDrawable } from './upload.js';
import { compileFeatureStyle } from '../style/feature_style.js';
import { loadPassGraph } from './load.js';
import { passGraphFailure } from './pass_graph.js';

const PASS_TYPES = { scene: ScenePass, fullscreen: FullscreenPass, edges: EdgesPass };

function checkedStyle(style) {
  const errors = validateStyle(style);
  if (errors.length) throw new Error(`invalid style: ${errors.join('; ')}`);
  return style;
}

class NprRenderer {
  constructor(gl, { passGraph, passSchema, shaderSources, images }, style) {
    if (!(typeof WebGL2RenderingContext !== 'undefined' && gl instanceof WebGL2RenderingContext) && !gl.texStorage2D) {
      throw new Error('createNprRenderer: needs a WebGL2 context');
    }
    if (!gl.getExtension('EXT_color_buffer_float')) {
      throw new Error('createNprRenderer: WebGL2 extension EXT_color_buffer_float (float render targets) is missing');
    }
    if (!passSchema) throw new Error('createNprRenderer: passSchema (shaders/passes.schema.json) is missing');
    const failure = passGraphFailure(passGraph, passSchema);
    if (failure) throw new Error(failure);
    // Blending into a 32-bit float target (the fog pass onto `lit`) needs EXT_float_blend.
    const blends32 = passGraph.passes.some((p) => p.state?.blend && p.outputs.some((o) => /32F$/.test(passGraph.targets[o]?.format ?? '')));
    if (blends32 && !gl.getExtension('EXT_float_blend')) {
      throw new Error('createNprRenderer: WebGL2 extension EXT_float_blend (blending into float targets) is missing');
    }
    this.gl = gl;
    // a drawable without style arrays reads these constants: the palette's colour
    // (the GL default, (0, 0, 0, 1), would paint it black) and shown
    gl.vertexAttrib4f(3, 0, 0, 0, 0);
    gl.vertexAttrib4f(4, 1, 0, 0, 0);
    gl.vertexAttrib4f(6, 0, 0, 0, 0);  // no façade parameters: no floors
    gl.vertexAttrib4f(7, 0, 0, 0, 0);
    this.graph = passGraph;
    this.setStyle(style);
    this.targets = new Targets(gl, passGraph.targets);
    this.passes = passGraph.passes.map((desc) => new PASS_TYPES[desc.type](gl, desc, shaderSources, this.targets, images));
  }

  setSize(width, height) {
    if (this.targets.setSize(width, height)) for (const p of this.passes) p.setSize();
  }

  setStyle(style) {
    this.style = checkedStyle(style);
    // the feature style, compiled once (validateStyle has refused a malformed one)
    const key = JSON.stringify(this.style.features ?? null);
    if (key !== this.featureKey) {
      this.featureKey = key;
      this.featureStyle = this.style.features ? compileFeatureStyle(this.style.features, this.style.name ?? '').style : null;
      this.styleWarnings = [];
    }
  }

  // Evaluation failures of the feature style (docs/styling.md): the feature keeps the
  // defaults; the first failure of each drawable is kept here and logged once.
  styleDrawables(drawables) {
    for (const d of drawables) {
      if (!d || d.styleKey === this.featureKey) continue;
      for (const e of styleDrawable(this.gl, d, this.featureStyle, this.featureKey)) {
        if (this.styleWarnings.length === 0) console.warn(`merian: drawable ${d.id}: ${e}`);
        this.styleWarnings.push(`drawable ${d.id}: ${e}`);
      }
    }
  }

  createDrawable({ id = 0, content, matrix = null }) {
    return uploadPrimitive(this.gl, content, { id, matrix });
  }

  disposeDrawable(d) {
    disposeDrawable(this.gl, d);
  }

  // camera: cameraAt() of client/src/core/camera.js; drawn at camera.width × camera.height;
  // camera.sceneRadius (m, optional): the tileset root box's half-diagonal (scales fog and fades).
  // profile: an array that gets {name, type, ms} per pass, each pass timed alone by a
  // 1-pixel read of the canvas after it (the read drains the GL command stream, so
  // a profiled frame is slower than a plain one; scripts/bench/frame_vs_cesium.mjs).
  render({ drawables = [], camera, style = this.style, profile = null }) {
    const gl = this.gl;
    if (style !== this.style) this.setStyle(style);
    this.setSize(camera.width, camera.height);
    gl.viewport(0, 0, camera.width, camera.height);
    gl.disable(gl.SCISSOR_TEST);
    this.styleDrawables(drawables);
    // style distances scale with the scene (docs/rendering.md "Scene scale"): camera.sceneRadius, the root box's half-diagonal
    const frame = { camera, style: this.style, drawables, sceneReference: this.graph.scene_scale?.reference_radius ?? 0 };
    if (!profile) for (const p of this.passes) p.render(frame);
    else {
      const px = new Uint8Array(4);
      const drain = () => { gl.bindFramebuffer(gl.FRAMEBUFFER, null); gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px); };
      drain();
      for (const p of this.passes) {
        const t0 = performance.now();
        p.render(frame);
        drain();
        profile.push({ name: p.desc.name, type: p.desc.type, ms: performance.now() - t0 });
      }
    }
    gl.disable(gl.STENCIL_TEST);
    gl.colorMask(true, true, true, true);
    for (let i = 0; i < 8; i++) { gl.activeTexture(gl.TEXTURE0 + i); gl.bindTexture(gl.TEXTURE_2D, null); }
    gl.activeTexture(gl.TEXTURE0);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }

  // Canvas pixel (origin top-left) → {drawableId, featureId} of the last frame, or null.
  readFeatureId(x, y) {
    const gl = this.gl;
    const target = this.graph.picking;
    const pass = this.passes.find((p) => p.outputs.includes(target));
    if (!pass || x < 0 || y < 0 || x >= this.targets.width || y >= this.targets.height) return null;
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, pass.fbo);
    gl.readBuffer(gl.COLOR_ATTACHMENT0 + pass.outputs.indexOf(target));
    const px = new Uint32Array(4);
    gl.readPixels(Math.floor(x), this.targets.height - 1 - Math.floor(y), 1, 1, gl.RGBA_INTEGER, gl.UNSIGNED_INT, px);
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, null);
    if (px[1] === 0) return null; // background
    return { drawableId: px[1] - 1, featureId: px[0] };
  }

  dispose() {
    for (const p of this.passes) p.dispose();
    this.targets.dispose();
  }
}

// With {passGraph, passSchema, shaderSources} (what loadPassGraph gives): the renderer.
// With {shaderBase} instead: a Promise of it, after fetching them from there.
// images: file → {width, height, data: Uint8Array RGBA} for passes.json "textures".
export function createNprRenderer(gl, { passGraph, passSchema, shaderSources, images = {}, style, shaderBase = '/shaders/' } = {}) {
  if (passGraph && shaderSources) return new NprRenderer(gl, { passGraph, passSchema, shaderSources, images }, style);
  return loadPassGraph(shaderBase).then((g) => new NprRenderer(gl, g, style));
}
