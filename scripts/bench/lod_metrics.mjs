// Picture metrics of the level-of-abstraction benchmark (scripts/bench/lod.mjs) and
// its CI-sized test (tests/e2e/lod_city.test.mjs): building pixels of a mask-style
// render, the share of the view the input footprints cover, pixels differing from
// the full-detail render, and edge flicker between consecutive frames.
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import pixelmatch from 'pixelmatch';
import { PNG } from 'pngjs';
import { parseTilesetJson } from '../../client/src/core/tileset_json.js';
import { parseGlb } from '../../client/src/core/glb.js';

const require = createRequire(import.meta.url);

// The mask style (config/styles/default.json reduced to two flat colours): buildings
// pure red, ground, sky and fog pure blue; no edges, strokes, shadows, fog or tones.
export function maskStyle(base) {
  const s = structuredClone(base);
  s.name = 'lod-mask';
  s.base_colors = [[1, 0, 0]];
  s.tones = { thresholds: [0.15, 0.6], colors: [[1, 1, 1], [1, 1, 1], [1, 1, 1]] };
  s.background = { sky: [0, 0, 1], ground: [0, 0, 1] };
  s.fog = { color: [0, 0, 1], start: 1e9, end: 2e9 };
  s.edges = { ...s.edges, strength: 0 };
  if (s.strokes) s.strokes = { ...s.strokes, weight: 0 };
  delete s.features;  // no feature colours: buildings stay pure red
  delete s.shadows;
  return s;
}

// The edge style: white buildings and ground, black image-space edges at full
// strength, no fog fade: an edge pixel is a dark pixel.
export function edgeStyle(base) {
  const s = maskStyle(base);
  s.name = 'lod-edges';
  s.base_colors = [[1, 1, 1]];
  s.background = { sky: [1, 1, 1], ground: [1, 1, 1] };
  s.fog = { color: [1, 1, 1], start: 1e9, end: 2e9 };
  s.edges = { ...base.edges, color: [0, 0, 0], strength: 1, fade_start: 1e9, fade_end: 2e9 };
  return s;
}

export const readPng = (file) => PNG.sync.read(readFileSync(file));

// Share of pixels showing a building in a mask-style picture.
export function buildingMask({ data, width, height }) {
  const m = new Uint8Array(width * height);
  for (let i = 0; i < m.length; i++) m[i] = data[4 * i] > 127 && data[4 * i + 2] < 128 ? 1 : 0;
  return m;
}

// Share of pixels showing an edge in an edge-style picture.
export function edgeMask({ data, width, height }) {
  const m = new Uint8Array(width * height);
  for (let i = 0; i < m.length; i++) m[i] = data[4 * i] + data[4 * i + 1] + data[4 * i + 2] < 384 ? 1 : 0;
  return m;
}

export const share = (mask) => mask.reduce((a, v) => a + v, 0) / mask.length;

// Edge flicker between two consecutive frames: the share of the edge pixels of
// either frame that are edge pixels in only one of them.
export function flicker(a, b) {
  let either = 0, flips = 0;
  for (let i = 0; i < a.length; i++) {
    if (a[i] | b[i]) either += 1;
    if (a[i] !== b[i]) flips += 1;
  }
  return either ? flips / either : 0;
}

// Share of pixels differing between two pictures (pixelmatch threshold 0.1, as
// the reference-picture tests: anti-aliased pixels counted).
export function differing(a, b) {
  return pixelmatch(a.data, b.data, null, a.width, a.height, { threshold: 0.1, includeAA: true }) / (a.width * a.height);
}

// The input footprints: the ground faces (surface tag 0) of every leaf tile, in the
// root frame, as triangles [x0, y0, x1, y1, x2, y2] — the leaves are the full-detail
// buildings, their ground faces the input polygons after repair (docs/tile-format.md).
export async function footprintTriangles(tilesetDir) {
  const file = path.join(tilesetDir, 'tileset.json');
  const tree = parseTilesetJson(JSON.parse(readFileSync(file, 'utf8')), 'file://' + file);
  if (!tree.ok) throw new Error(tree.error);
  const draco = await require('draco3d').createDecoderModule({});
  const out = [];
  for (const tile of tree.value.tiles) {
    if (tile.children.length > 0 || !tile.contentUri) continue;
    const buf = readFileSync(path.join(tilesetDir, tile.contentUri));
    const g = parseGlb(buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength), { draco, name: tile.contentUri });
    if (!g.ok) throw new Error(g.error);
    const { positions, indices, surfaces } = g.value;
    if (!surfaces) throw new Error(`${tile.contentUri}: no surface tags`);
    const m = tile.contentMatrix;
    const xy = (v) => {
      const x = positions[3 * v], y = positions[3 * v + 1], z = positions[3 * v + 2];
      return [m[0] * x + m[4] * y + m[8] * z + m[12], m[1] * x + m[5] * y + m[9] * z + m[13]];
    };
    for (let t = 0; t < indices.length; t += 3) {
      if (surfaces[indices[t]] !== 0) continue;
      out.push([...xy(indices[t]), ...xy(indices[t + 1]), ...xy(indices[t + 2])]);
    }
  }
  return out;
}

// Share of the view the footprints cover on the ground (z = 0), rasterized through
// the camera's clip matrix at `ss` × `ss` samples per pixel: overlapping footprints
// count once, as in a picture.
export function footprintShare(triangles, clip, width, height, ss = 4) {
  const W = width * ss, H = height * ss;
  const covered = new Uint8Array(W * H);
  const project = (x, y) => {
    const cx = clip[0] * x + clip[4] * y + clip[12];
    const cy = clip[1] * x + clip[5] * y + clip[13];
    const cw = clip[3] * x + clip[7] * y + clip[15];
    return cw > 0 ? [((cx / cw + 1) / 2) * W, ((cy / cw + 1) / 2) * H] : null;
  };
  for (const t of triangles) {
    const a = project(t[0], t[1]), b = project(t[2], t[3]), c = project(t[4], t[5]);
    if (!a || !b || !c) continue;
    const area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (area === 0) continue;
    const x0 = Math.max(0, Math.floor(Math.min(a[0], b[0], c[0]))), x1 = Math.min(W - 1, Math.ceil(Math.max(a[0], b[0], c[0])));
    const y0 = Math.max(0, Math.floor(Math.min(a[1], b[1], c[1]))), y1 = Math.min(H - 1, Math.ceil(Math.max(a[1], b[1], c[1])));
    for (let y = y0; y <= y1; y++) {
      const py = y + 0.5;
      for (let x = x0; x <= x1; x++) {
        const px = x + 0.5;
        // barycentric signs, either winding
        const w0 = (b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0]);
        const w1 = (c[0] - b[0]) * (py - b[1]) - (c[1] - b[1]) * (px - b[0]);
        const w2 = (a[0] - c[0]) * (py - c[1]) - (a[1] - c[1]) * (px - c[0]);
        if ((w0 >= 0 && w1 >= 0 && w2 >= 0) || (w0 <= 0 && w1 <= 0 && w2 <= 0)) covered[y * W + x] = 1;
      }
    }
  }
  return share(covered);
}
