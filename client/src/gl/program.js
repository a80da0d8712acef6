// Programs of the pass graph and uniform values from their declared sources
// (style field / camera / drawable / constant) — the twin of pass_runner.cpp.
import { multiply } from '../core/mat4.js';
import { FACADE_LOD_VEC4, eyeInMesh, facadeLevels, packFacadeLevels } from '../core/facade_lod.js';
import { facadeSettings } from './style.js';

function compile(gl, stage, name, source) {
  const s = gl.createShader(stage);
  gl.shaderSource(s, source); // as is: the "#version 300 es" line stays first
  gl.compileShader(s);
  if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) {
    const log = gl.getShaderInfoLog(s);
    gl.deleteShader(s);
    throw new Error(`shader ${name}: ${log}`);
  }
  return s;
}

// One uniform of passes.json as setUniform reads it; location and size from the linked program.
export function uniformOf(name, spec, location, size = 1) {
  return {
    name,
    type: spec.type,
    kind: Object.keys(spec.source)[0],
    key: Object.values(spec.source)[0],
    source: spec.source,
    fallback: spec.default, // used when the style has no such field
    scale: spec.scale, // "scene": times sceneScale(camera.sceneRadius, passes.json scene_scale)
    names: spec.names, // a style string's index in this list is the value
    location,
    size,
  };
}

export function createProgram(gl, desc, sources) {
  for (const f of [desc.vertex, desc.fragment]) {
    if (typeof sources[f] !== 'string') throw new Error(`pass ${desc.name}: shader ${f} not loaded`);
  }
  const vs = compile(gl, gl.VERTEX_SHADER, desc.vertex, sources[desc.vertex]);
  const fs = compile(gl, gl.FRAGMENT_SHADER, desc.fragment, sources[desc.fragment]);
  const program = gl.createProgram();
  gl.attachShader(program, vs);
  gl.attachShader(program, fs);
  gl.linkProgram(program);
  gl.deleteShader(vs);
  gl.deleteShader(fs);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
    throw new Error(`pass ${desc.name}: link: ${gl.getProgramInfoLog(program)}`);
  }
  // Declared array sizes, so a longer style array is clamped like in C++.
  const sizes = new Map();
  const n = gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS);
  for (let i = 0; i < n; i++) {
    const info = gl.getActiveUniform(program, i);
    sizes.set(info.name.replace(/\[0\]$/, ''), info.size);
  }
  const uniforms = Object.entries(desc.uniforms || {}).map(([name, spec]) =>
    uniformOf(name, spec, gl.getUniformLocation(program, name), sizes.get(name) ?? 1));
  const samplers = Object.entries(desc.inputs || {}).map(([name, target]) => ({
    location: gl.getUniformLocation(program, name),
    target,
  }));
  return { program, uniforms, samplers };
}

// docs/rendering.md "Scene scale": style distances (fog, edge and stroke fades)
// are tuned for a scene of radius `reference` (passes.json scene_scale); a larger
// tileset (root box half-diagonal `radius`) stretches them by radius / reference.
// pass_graph.cpp scene_scale() is the same rule; both run tests/data/passes/scene_scale.json.
export function sceneScale(radius, reference) {
  return reference > 0 && radius > reference ? radius / reference : 1;
}

// "a.b.c" in a style; undefined if absent.
export function styleLookup(style, path) {
  let cur = style;
  for (const k of path.split('.')) {
    if (cur === null || typeof cur !== 'object' || Array.isArray(cur) || !(k in cur)) return undefined;
    cur = cur[k];
  }
  return cur;
}

const flat = (v) => (Array.isArray(v) ? v.flatMap(flat) : typeof v === 'number' ? [v] : []);
const COMPONENTS = { vec2: 2, vec3: 3, 'vec3[]': 3, vec4: 4, 'vec4[]': 4, mat4: 16 };

// The façade levels of a drawable's buildings for this frame (core/facade_lod.js),
// with the levels it last drew as the hysteresis' state; plain without parameters.
function facadeLod(drawable, frame) {
  const features = drawable.facadeFeatures;
  if (!features || !features.length) return new Float32Array(4 * FACADE_LOD_VEC4);
  const cam = frame.camera;
  const eye = eyeInMesh(drawable.modelMatrix, cam.eye);
  const state = drawable.facadeState ?? { levels: null };
  const levels = facadeLevels(features, eye, (cam.projection[5] * cam.height) / 2, facadeSettings(frame.style), state.levels);
  state.levels = levels;
  return packFacadeLevels(levels);
}

function values(u, frame, drawable) {
  const cam = frame.camera;
  switch (u.kind) {
    case 'style':
    case 'style_length': {
      let v = styleLookup(frame.style, u.key);
      if (v === undefined) v = u.fallback;
      if (v === undefined) throw new Error(`uniform ${u.name}: style has no '${u.key}'`);
      if (u.kind === 'style_length') return [Array.isArray(v) ? v.length : 0];
      if (typeof v === 'string' && u.names) {
        const i = u.names.indexOf(v);
        if (i < 0) throw new Error(`uniform ${u.name}: '${v}' is none of its names`);
        return [i];
      }
      const k = u.scale === 'scene' ? sceneScale(cam.sceneRadius ?? 0, frame.sceneReference) : 1;
      return flat(v).map((x) => x * k);
    }
    case 'constant':
      return flat(u.key);
    case 'camera':
      switch (u.key) {
        case 'view': return cam.view;
        case 'projection': return cam.projection;
        case 'inverse_projection': return cam.inverseProjection;
        case 'eye': return cam.eye;
        case 'near': return [cam.near];
        case 'far': return [cam.far];
        case 'viewport': return [cam.width, cam.height];
        default: throw new Error(`uniform ${u.name}: unknown camera field ${u.key}`);
      }
    case 'drawable':
      switch (u.key) {
        case 'model_view': return multiply(cam.view, drawable.modelMatrix);
        case 'id': return [(drawable.id ?? drawable.index) + 1];
        case 'fade': return [drawable.fade ?? 1];
        case 'facade_lod': return facadeLod(drawable, frame);
        default: throw new Error(`uniform ${u.name}: unknown drawable field ${u.key}`);
      }
    default:
      throw new Error(`uniform ${u.name}: unknown source ${u.kind}`);
  }
}

export function setUniform(gl, u, frame, drawable) {
  if (u.location === null) return; // not used by the shader
  const v = Float32Array.from(values(u, frame, drawable)); // doubles → float32 at the upload, as in C++
  const n = COMPONENTS[u.type] ?? 1;
  const array = u.type.endsWith('[]');
  const count = array ? Math.min(Math.floor(v.length / n), u.size) : 1;
  if ((!array && v.length !== n) || v.length < n * count) {
    throw new Error(`uniform ${u.name}: expected ${u.type}, got ${v.length} numbers`);
  }
  const data = v.subarray(0, n * count);
  switch (u.type) {
    case 'int': gl.uniform1i(u.location, Math.trunc(v[0])); break;
    case 'uint': gl.uniform1ui(u.location, Math.trunc(v[0])); break;
    case 'float': case 'float[]': gl.uniform1fv(u.location, data); break;
    case 'vec2': gl.uniform2fv(u.location, data); break;
    case 'vec3': case 'vec3[]': gl.uniform3fv(u.location, data); break;
    case 'vec4': case 'vec4[]': gl.uniform4fv(u.location, data); break;
    case 'mat4': gl.uniformMatrix4fv(u.location, false, data); break;
    default: throw new Error(`uniform ${u.name}: unknown type ${u.type}`);
  }
}
