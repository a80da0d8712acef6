// The browser viewer: wires the tileset (client/src/core/tileset.js), the glb
// reader, the controls and the NPR pass runner (client/src/gl). Renders on demand:
// only when the camera, the style or the set of loaded tiles changes.
import { loadTileset, TileState } from '../core/tileset.js';
import { parseGlb, featureProperties } from '../core/glb.js';
import { evaluateFeature } from '../style/feature_style.js';
import { toStr } from '../style/evaluate.js';
import { frameBox } from '../core/controls.js';
import { groundOf, keepAboveGround, PLANE } from '../core/ground.js';
import { geodeticToEcefDeg, ecefToGeodeticDeg } from '../core/geodesy.js';
import { transformPoint } from '../core/mat4.js';
import { cameraAt } from '../core/camera.js';
import { pixelRay, surfaceAlongRay } from '../core/surface_pick.js';
import { attachInput } from './input.js';
import { Fader } from '../core/fade.js';

export class Viewer {
  constructor({ canvas, gl = null, renderer, draco, parser = null, style, params, fadeMs, onStatus = () => {}, onPick = () => {}, onCameraChange = () => {} }) {
    this.canvas = canvas;
    this.parser = parser;
    this.loadTimings = [];
    this.gl = gl;
    this.renderer = renderer;
    this.draco = draco;
    this.style = style;
    this.params = params;
    this.onStatus = onStatus;
    this.onPick = onPick;
    this.onCameraChange = onCameraChange;
    this.tileset = null;
    this.ground = PLANE; // docs/tile-format.md "Ground"
    this.rootCamera = null; // {eye (root frame), heading, pitch, fov}
    this.drawables = new Map(); // tile id → drawable
    this.fader = new Fader({ durationMs: fadeMs });
    this.passProfile = null; // measurePasses: an array the next frame fills per pass
    this.frameRequested = false;
    this.dirty = true;
    this.lastStatus = null;
    this.idleWaiters = [];
    this.errors = [];
    this.frames = 0;
    this.lastFrameMs = 0;
  }

  async open(tilesetUrl) {
    const r = await loadTileset(tilesetUrl, {
      parseContent: async (buffer, tile) => this.parseTile(buffer, tile),
      disposeContent: (tile) => this.disposeTile(tile),
      maxConcurrent: 4,
    });
    if (!r.ok) return r;
    this.tileset = r.value;
    for (const w of r.warnings) console.warn(w);
    this.tileset.on('change', () => this.requestRender());
    this.tileset.on('tilefailed', ({ tile, error }) => {
      this.errors.push(error);
      console.warn(`merian: tile ${tile.contentUri} failed: ${error}`);
    });
    const ground = groundOf(this.tileset.json);
    if (!ground.ok) console.warn(`merian: ${ground.error}; the ground is the plane z = 0`);
    this.ground = ground.ok ? ground.value : PLANE;
    const cam = this.params.camera;
    if (cam) this.setGeodeticCamera(cam);
    else this.rootCamera = keepAboveGround(frameBox(this.tileset.rootBounds(), { fov: this.params.fov ?? 45 }), this.ground);
    attachInput(this.canvas, {
      getCamera: () => this.rootCamera,
      setCamera: (c) => { this.rootCamera = keepAboveGround(c, this.ground); this.requestRender(); this.onCameraChange(); },
      groundZ: (x, y) => this.ground.heightAt(x, y),
      onClick: (x, y) => this.onPick(this.pick(x, y)),
      viewport: () => this.viewportCss(),
    });
    this.requestRender();
    return { ok: true, value: this };
  }

  // Parses in the worker pool when the viewer has one (`parser`, ui/tile_parser.js),
  // else on this thread; then uploads. loadTimings records, per tile, the
  // milliseconds this thread spent on it (parse here + upload) and the parse itself.
  async parseTile(buffer, tile) {
    const name = tile.contentUri;
    let mainMs = 0;
    let g;
    if (this.parser) {
      g = await this.parser.parse(buffer, name);
    } else {
      const t0 = performance.now();
      g = parseGlb(buffer, { draco: this.draco, name, requireDraco: false });
      if (g.ok) g.parseMs = performance.now() - t0;
      mainMs += performance.now() - t0;
    }
    if (!g.ok) return g;
    const t1 = performance.now();
    try {
      const drawable = this.renderer.createDrawable({ id: tile.id, content: g.value, matrix: tile.contentMatrix });
      this.drawables.set(tile.id, drawable);
    } catch (err) {
      return { ok: false, error: `GL upload failed: ${err && err.message ? err.message : err}`, warnings: [] };
    }
    mainMs += performance.now() - t1;
    this.loadTimings.push({ uri: name, inWorker: !!this.parser, parseMs: g.parseMs ?? null, mainMs });
    return g;
  }

  disposeTile(tile) {
    const d = this.drawables.get(tile.id);
    this.fader.forget(tile);
    if (d) {
      this.renderer.disposeDrawable(d);
      this.drawables.delete(tile.id);
    }
  }

  viewportCss() {
    return { width: this.canvas.clientWidth || this.canvas.width, height: this.canvas.clientHeight || this.canvas.height };
  }

  // {lon, lat, height, heading, pitch, fov} of the current view.
  get camera() {
    if (!this.rootCamera || !this.tileset) return null;
    const g = ecefToGeodeticDeg(transformPoint(this.tileset.rootTransform, this.rootCamera.eye));
    return { lon: g.lon, lat: g.lat, height: g.height, heading: this.rootCamera.heading, pitch: this.rootCamera.pitch, fov: this.rootCamera.fov };
  }

  set camera(cam) {
    this.setGeodeticCamera(cam);
  }

  setGeodeticCamera(cam) {
    const c = { heading: 0, pitch: -45, fov: 45, ...cam };
    const eye = transformPoint(this.tileset.rootInverse, geodeticToEcefDeg(c.lon, c.lat, c.height));
    // a camera below the terrain is lifted above it (docs/rendering.md "Ground")
    this.rootCamera = keepAboveGround({ eye, heading: c.heading, pitch: c.pitch, fov: c.fov }, this.ground);
    this.requestRender();
  }

  // Returns {ok} or {ok: false, error} (the renderer validates styles and lists
  // every broken rule); a rejected style leaves the current one in place.
  setStyle(style) {
    try {
      this.renderer.setStyle(style);
    } catch (err) {
      return { ok: false, error: err && err.message ? err.message : String(err) };
    }
    this.style = style;
    this.requestRender();
    return { ok: true };
  }

  requestRender() {
    this.dirty = true;
    if (this.frameRequested) return;
    this.frameRequested = true;
    requestAnimationFrame(() => {
      this.frameRequested = false;
      this.drawFrame();
    });
  }

  drawFrame() {
    this.dirty = false;
    const t0 = performance.now();
    const width = this.canvas.width, height = this.canvas.height;
    const frame = { ...cameraAt(this.rootCamera, width, height), sceneRadius: this.tileset.rootBounds().radius };
    const status = this.tileset.update({
      eye: frame.eye,
      clip: frame.clip,
      viewportHeight: height,
      fovY: (this.rootCamera.fov * Math.PI) / 180,
      maxSse: this.params.maxSse ?? this.style.max_sse ?? 16,
    });
    const ready = (tile) => tile.state === TileState.LOADED && this.drawables.has(tile.id);
    // Level changes cross-fade (core/fade.js): tiles leaving the selection stay
    // drawn, fading out, while the ones replacing them fade in.
    const drawables = [];
    for (const { tile, fade } of this.fader.update(status.selected.filter(ready), t0, ready)) {
      const d = this.drawables.get(tile.id);
      d.fade = fade;
      drawables.push(d);
    }
    try {
      this.renderer.render({ camera: frame, drawables, width, height, profile: this.passProfile });
    } catch (err) {
      this.fail(`rendering failed: ${err && err.message ? err.message : err}`);
      return;
    }
    this.frames += 1;
    this.lastDrawn = drawables;
    this.lastFrameMs = performance.now() - t0;
    const fading = this.fader.active;
    this.lastStatus = { ...status, idle: status.idle && !fading, fading, selected: status.selected.length, requested: status.requested.length, drawn: drawables.length };
    this.onStatus(this.lastStatus, this);
    if (fading) this.requestRender();
    else if (status.idle && !this.dirty) {
      const waiters = this.idleWaiters;
      this.idleWaiters = [];
      for (const w of waiters) w.resolve(this.summary());
    }
  }

  // Buildings per façade level (core/facade_lod.js: plain, bands, windows) in the
  // drawables of the last frame, for tests and the façade benchmark.
  facadeLevelCounts() {
    const counts = [0, 0, 0];
    for (const d of this.lastDrawn ?? []) for (const l of d.facadeState?.levels ?? []) counts[l] += 1;
    return counts;
  }

  // The façade levels of the last frame per drawn tile: {tile id: [level per feature]}.
  facadeLevelsByTile() {
    const out = {};
    for (const d of this.lastDrawn ?? []) if (d.facadeState?.levels) out[d.id] = Array.from(d.facadeState.levels);
    return out;
  }

  // Mean wall time of n synchronous frames (readPixels waits for the GPU), in ms.
  measureFrames(n = 10) {
    const gl = this.gl;
    const px = new Uint8Array(4);
    const t0 = performance.now();
    for (let i = 0; i < n; i++) {
      this.drawFrame();
      if (gl) gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    }
    return (performance.now() - t0) / n;
  }

  // Per pass of shaders/passes.json, {name, type, ms}: the median over n frames of
  // each pass timed alone (NprRenderer.render's profile).
  measurePasses(n = 5) {
    const runs = [];
    for (let i = 0; i < n; i++) {
      this.passProfile = [];
      this.drawFrame();
      runs.push(this.passProfile);
    }
    this.passProfile = null;
    const median = (v) => { const s = [...v].sort((a, b) => a - b); return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2; };
    return (runs[0] ?? []).map((p, k) => ({ name: p.name, type: p.type, ms: median(runs.map((r) => r[k].ms)) }));
  }

  summary() {
    const s = this.lastStatus || {};
    return { selected: s.selected ?? 0, drawn: s.drawn ?? 0, failed: s.failed ?? 0, frames: this.frames, lastFrameMs: this.lastFrameMs, errors: [...this.errors] };
  }

  // Resolves once every selected tile is loaded (or failed) and a frame was drawn
  // after that.
  whenIdle() {
    if (this.fatal) return Promise.reject(new Error(this.fatal));
    if (!this.dirty && !this.frameRequested && this.lastStatus && this.lastStatus.idle) return Promise.resolve(this.summary());
    return new Promise((resolve, reject) => {
      this.idleWaiters.push({ resolve, reject });
      this.requestRender();
    });
  }

  fail(message) {
    this.fatal = message;
    for (const w of this.idleWaiters) w.reject(new Error(message));
    this.idleWaiters = [];
  }

  // Root-frame point → CSS pixel {x, y, depth} with the current camera (null behind the eye).
  projectToScreen(p) {
    const frame = cameraAt(this.rootCamera, this.canvas.width, this.canvas.height);
    const m = frame.clip;
    const x = m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12];
    const y = m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13];
    const z = m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14];
    const w = m[3] * p[0] + m[7] * p[1] + m[11] * p[2] + m[15];
    if (w <= 0) return null;
    const css = this.viewportCss();
    return { x: ((x / w + 1) / 2) * css.width, y: ((1 - y / w) / 2) * css.height, depth: z / w };
  }

  // Screen points of roof centres (upward-facing triangles) of loaded features,
  // nearest to the screen centre first — for tests and tours.
  roofPoints(limit = 20) {
    const css = this.viewportCss();
    const out = [];
    for (const tile of this.tileset.drawable()) {
      const c = tile.content;
      const m = tile.contentMatrix;
      const seen = new Set();
      for (let t = 0; t < c.indices.length; t += 3) {
        const i0 = c.indices[t], i1 = c.indices[t + 1], i2 = c.indices[t + 2];
        const f = c.featureIds ? c.featureIds[i0] : 0;
        if (seen.has(f) || !c.normals || c.normals[3 * i0 + 1] < 0.9) continue; // glTF y is up
        seen.add(f);
        const q = [0, 1, 2].map((k) => (c.positions[3 * i0 + k] + c.positions[3 * i1 + k] + c.positions[3 * i2 + k]) / 3);
        const r = [m[0] * q[0] + m[4] * q[1] + m[8] * q[2] + m[12], m[1] * q[0] + m[5] * q[1] + m[9] * q[2] + m[13], m[2] * q[0] + m[6] * q[1] + m[10] * q[2] + m[14]];
        const s = this.projectToScreen(r);
        if (!s || s.x < 2 || s.y < 2 || s.x > css.width - 2 || s.y > css.height - 2) continue;
        out.push({ x: s.x, y: s.y, tile: tile.contentUri, featureId: f, d: Math.hypot(s.x - css.width / 2, s.y - css.height / 2) });
      }
    }
    out.sort((a, b) => a.d - b.d);
    return out.slice(0, limit);
  }

  // Feature under CSS pixel (x, y): {tile, featureId, properties} or null; properties
  // gain `surface` (ground, wall, roof) when the tile has surface tags.
  pick(x, y) {
    const sx = this.canvas.width / (this.canvas.clientWidth || this.canvas.width);
    const sy = this.canvas.height / (this.canvas.clientHeight || this.canvas.height);
    const hit = this.renderer.readFeatureId(Math.floor(x * sx), Math.floor(y * sy));
    if (!hit) return null;
    const tile = this.tileset.tiles[hit.drawableId];
    if (!tile || tile.state !== TileState.LOADED) return null;
    const properties = featureProperties(tile.content, hit.featureId);
    if (!properties) return null;
    const css = this.viewportCss();
    const ray = pixelRay(cameraAt(this.rootCamera, this.canvas.width, this.canvas.height), x, y, css.width, css.height);
    const surface = surfaceAlongRay(tile.content, tile.contentMatrix, hit.featureId, ray);
    if (surface) properties.surface = surface;
    // the feature style's meta (docs/styling.md), evaluated for this feature, as meta.<name>
    const fs = this.renderer.featureStyle;
    if (fs && fs.props.meta) {
      const table = (tile.content.propertyTable && tile.content.propertyTable.properties) || {};
      const r = evaluateFeature(fs, (n) => (table[n] ? table[n][hit.featureId] : undefined));
      for (const [k, v] of Object.entries(r.meta ?? {})) properties[`meta.${k}`] = toStr(v);
      if (r.error) properties['meta.error'] = r.error;
    }
    return { tile: tile.contentUri, featureId: hit.featureId, properties };
  }
}
