// Same boxes and camera as render_boxes() in server/src/render/bench_main.cpp.
import { createNprRenderer, loadPassGraph } from '/src/gl/index.js';
import { cameraAt } from '/src/core/camera.js';

function box(i) {
  const x0 = i * 30 - 70, x1 = x0 + 20, y0 = (i % 2) * 25 - 10, y1 = y0 + 20, z1 = 10 + 12 * i;
  const faces = [
    [[x1, y0, 0], [x1, y1, 0], [x1, y1, z1], [x1, y0, z1]],
    [[x0, y1, 0], [x0, y0, 0], [x0, y0, z1], [x0, y1, z1]],
    [[x1, y1, 0], [x0, y1, 0], [x0, y1, z1], [x1, y1, z1]],
    [[x0, y0, 0], [x1, y0, 0], [x1, y0, z1], [x0, y0, z1]],
    [[x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]],
    [[x0, y1, 0], [x1, y1, 0], [x1, y0, 0], [x0, y0, 0]],
  ];
  const normals = [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]];
  const positions = [], norms = [], featureIds = [], indices = [];
  faces.forEach((f, k) => {
    const b = positions.length / 3;
    for (const c of f) { positions.push(...c); norms.push(...normals[k]); featureIds.push(i); }
    indices.push(b, b + 1, b + 2, b, b + 2, b + 3);
  });
  return { positions: Float32Array.from(positions), normals: Float32Array.from(norms), featureIds: Float32Array.from(featureIds), indices: Uint32Array.from(indices), nprEdges: boxEdges(i) };
}

// The 12 edges as decoded MERIAN_npr_edges (same order as bench_main.cpp).
export function boxEdges(i) {
  const x0 = i * 30 - 70, x1 = x0 + 20, y0 = (i % 2) * 25 - 10, y1 = y0 + 20, z1 = 10 + 12 * i;
  const ends = [], normals = [], info = [];
  let k = 0;
  const edge = (p0, p1, na, nb, cls) => {
    ends.push(p0, p1); normals.push(...na, ...nb);
    info.push(cls | ((((i * 12 + k++) * 37) & 0xfff) << 4));
  };
  for (const y of [y0, y1]) for (const z of [0, z1]) edge([x0, y, z], [x1, y, z], [0, y === y0 ? -1 : 1, 0], [0, 0, z === 0 ? -1 : 1], z === 0 ? 5 : 3);
  for (const x of [x0, x1]) for (const z of [0, z1]) edge([x, y0, z], [x, y1, z], [x === x0 ? -1 : 1, 0, 0], [0, 0, z === 0 ? -1 : 1], z === 0 ? 5 : 3);
  for (const x of [x0, x1]) for (const y of [y0, y1]) edge([x, y, 0], [x, y, z1], [x === x0 ? -1 : 1, 0, 0], [0, y === y0 ? -1 : 1, 0], 4);
  return { endpoints: Float32Array.from(ends.flat()), normals: Float32Array.from(normals), info: Uint16Array.from(info), count: info.length };
}

async function main() {
  const canvas = document.getElementById('c');
  const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true, premultipliedAlpha: false });
  const styleName = new URLSearchParams(location.search).get('style') || 'default';
  const style = await (await fetch(`/styles/${styleName}.json`)).json();
  const renderer = await createNprRenderer(gl, { style, shaderBase: '/shaders/' });
  const drawables = [0, 1, 2, 3, 4].map((i) => renderer.createDrawable({ id: i, content: box(i) }));
  const camera = cameraAt({ eye: [10, -160, 80], heading: 5, pitch: -25, fov: 45 }, canvas.width, canvas.height);
  renderer.render({ drawables, camera });
  window.boxPick = (x, y) => renderer.readFeatureId(x, y);
  // Bad input is a clear error, not a broken picture.
  const { passGraph, passSchema, shaderSources, images } = await loadPassGraph('/shaders/');
  const errorOf = (f) => { try { f(); return null; } catch (err) { return err.message; } };
  const badGraph = JSON.parse(JSON.stringify(passGraph));
  badGraph.passes[1].inputs.u_depth = 'no_such_target';
  const badShader = { ...shaderSources, 'compose.frag': shaderSources['compose.frag'].replace('void main', 'void broken main') };
  window.boxErrors = {
    style: errorOf(() => createNprRenderer(gl, { passGraph, passSchema, shaderSources, images, style: { ...style, tones: { colors: style.tones.colors, thresholds: [0.5] } } })),
    target: errorOf(() => createNprRenderer(gl, { passGraph: badGraph, passSchema, shaderSources, images, style })),
    shader: errorOf(() => createNprRenderer(gl, { passGraph, passSchema, shaderSources: badShader, images, style })),
  };
  window.boxDone = true;
}

main().catch((err) => { window.boxError = String(err && err.message ? err.message : err); });
