// Fetches shaders/passes.json, its schema (passes.schema.json) and every shader
// file and texture it names (served at /shaders/); the graph is checked first
// (pass_graph.js), so a broken one fails here, naming the place.
import { passGraphFailure } from './pass_graph.js';

export async function loadPassGraph(base = '/shaders/', doFetch = (...a) => globalThis.fetch(...a)) {
  const root = base.endsWith('/') ? base : `${base}/`;
  const get = async (file) => {
    const res = await doFetch(`${root}${file}`);
    if (!res.ok) throw new Error(`${root}${file}: HTTP ${res.status}`);
    return res.text();
  };
  let passGraph, passSchema;
  try {
    passGraph = JSON.parse(await get('passes.json'));
  } catch (err) {
    throw new Error(`passes.json: ${err.message}`);
  }
  try {
    passSchema = JSON.parse(await get('passes.schema.json'));
  } catch (err) {
    throw new Error(`passes.schema.json: ${err.message}`);
  }
  const failure = passGraphFailure(passGraph, passSchema);
  if (failure) throw new Error(failure);
  const files = new Set();
  for (const p of passGraph.passes) { files.add(p.vertex); files.add(p.fragment); }
  const shaderSources = {};
  const snippets = new Map();  // file → Promise of its text, fetched once
  const snippet = (file) => {
    if (!snippets.has(file)) snippets.set(file, get(file));
    return snippets.get(file);
  };
  await Promise.all([...files].map(async (f) => { shaderSources[f] = await expandIncludes(f, await get(f), snippet); }));
  // passes.json "textures": PNGs decoded to exact RGBA bytes (no premultiplication,
  // no colour-space conversion), as stb_image gives the OSMesa runner.
  const images = {};
  const textures = new Set(passGraph.passes.flatMap((p) => Object.values(p.textures || {})));
  await Promise.all([...textures].map(async (f) => {
    const res = await doFetch(`${root}${f}`);
    if (!res.ok) throw new Error(`${root}${f}: HTTP ${res.status}`);
    images[f] = await decodeImage(await res.blob(), `${root}${f}`);
  }));
  return { passGraph, passSchema, shaderSources, images };
}

// The include rule of shaders/README.md "Includes" (as pass_graph.cpp's
// expand_includes): a line `#include "NAME.glsl"` (a plain file of the shader
// folder) is replaced by that file's text; snippets include nothing themselves.
const DIRECTIVE = '#include "';
export async function expandIncludes(name, text, fetchSnippet) {
  const lines = text.split('\n');
  if (lines[lines.length - 1] === '') lines.pop();
  let out = '';
  for (let n = 0; n < lines.length; n++) {
    const line = lines[n];
    if (!line.startsWith(DIRECTIVE)) { out += `${line}\n`; continue; }
    const where = `shader ${name}:${n + 1}: `;
    const end = line.indexOf('"', DIRECTIVE.length);
    const file = end < 0 ? '' : line.slice(DIRECTIVE.length, end);
    const plain = file.length > 5 && file.endsWith('.glsl') && !/[\/\\]/.test(file) && file[0] !== '.';
    if (!plain || /[^ \t\r]/.test(line.slice(end + 1))) throw new Error(`${where}#include takes one plain .glsl file name in quotes`);
    let snippet;
    try {
      snippet = await fetchSnippet(file);
    } catch (err) {
      throw new Error(`${where}cannot read ${file} (${err.message})`);
    }
    if (snippet.startsWith(DIRECTIVE) || snippet.includes(`\n${DIRECTIVE}`)) throw new Error(`${where}${file} includes another file (snippets include nothing)`);
    out += snippet.endsWith('\n') || snippet === '' ? snippet : `${snippet}\n`;
  }
  return out;
}

async function decodeImage(blob, name) {
  let bmp;
  try {
    bmp = await createImageBitmap(blob, { premultiplyAlpha: 'none', colorSpaceConversion: 'none' });
  } catch (err) {
    throw new Error(`${name}: cannot decode image: ${err.message}`);
  }
  const canvas = new OffscreenCanvas(bmp.width, bmp.height);
  const gl = canvas.getContext('webgl2');
  // Read the bitmap through a texture: a 2D canvas would premultiply alpha.
  const tex = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, tex);
  gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
  gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, bmp);
  const fb = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0);
  const data = new Uint8Array(bmp.width * bmp.height * 4);
  gl.readPixels(0, 0, bmp.width, bmp.height, gl.RGBA, gl.UNSIGNED_BYTE, data);
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return { width: bmp.width, height: bmp.height, data };
}
