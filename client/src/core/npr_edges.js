// MERIAN_npr_edges (docs/tile-format.md): per principal edge its two decoded
// vertices (the CESIUM_primitive_outline pairs, then the smooth seams), both
// adjacent face normals, class and seed. No GL; the twin of tile_reader.cpp's
// read_npr_edges.
import { ok, fail } from './result.js';
import { readAccessor } from './buffers.js';

export const EDGE_CLASSES = ['ridge', 'hip', 'valley', 'eave', 'wall_corner', 'footprint', 'border', 'verge'];

// info bits: class 0-2, smooth (silhouette only) 3, seed 4-15.
export const edgeClass = (info) => info & 7;
export const edgeSmooth = (info) => (info >> 3) & 1;
export const edgeSeed = (info) => info >> 4;

// Octahedral snorm8 pair → unit vector (Meyer et al. 2010), as oct_decode8 in C++.
export function octDecode8(a, b, out, o) {
  let x = Math.max(a / 127, -1);
  let y = Math.max(b / 127, -1);
  const z = 1 - Math.abs(x) - Math.abs(y);
  const t = Math.max(-z, 0);
  x += x >= 0 ? -t : t;
  y += y >= 0 ? -t : t;
  const len = Math.hypot(x, y, z);
  out[o] = x / len; out[o + 1] = y / len; out[o + 2] = z / len;
}

// ext: the primitive's MERIAN_npr_edges object; normals: decoded NORMAL (xyz).
// Returns Result<{lines: Uint32Array, normals: Float32Array (6 per edge: face A, face B),
// info: Uint16Array, count}>.
export function decodeNprEdges(json, bin, ext, normals, vertexCount, what) {
  const w = `${what} MERIAN_npr_edges`;
  const idx = readAccessor(json, bin, ext.indices, `${w} indices`);
  if (!idx.ok) return idx;
  let lines = Uint32Array.from(idx.value);
  if (ext.smoothIndices !== undefined) {
    const s = readAccessor(json, bin, ext.smoothIndices, `${w} smoothIndices`);
    if (!s.ok) return s;
    const all = new Uint32Array(lines.length + s.value.length);
    all.set(lines);
    all.set(s.value, lines.length);
    lines = all;
  }
  const oct = readAccessor(json, bin, ext.normals, `${w} normals`);
  if (!oct.ok) return oct;
  const info = readAccessor(json, bin, ext.info, `${w} info`);
  if (!info.ok) return info;
  const n = lines.length / 2;
  if (lines.length % 2 || oct.value.length !== 2 * n || info.value.length !== n) {
    return fail(`${w}: ${n} edges but ${oct.value.length / 2} normals and ${info.value.length} infos`);
  }
  if (!normals) return fail(`${w}: the primitive has no NORMAL`);
  const out = new Float32Array(6 * n);
  for (let i = 0; i < n; i++) {
    const a = lines[2 * i];
    if (a >= vertexCount || lines[2 * i + 1] >= vertexCount) return fail(`${w}: edge ${i} index ≥ vertex count ${vertexCount}`);
    out[6 * i] = normals[3 * a]; out[6 * i + 1] = normals[3 * a + 1]; out[6 * i + 2] = normals[3 * a + 2];
    octDecode8(oct.value[2 * i], oct.value[2 * i + 1], out, 6 * i + 3);
  }
  return ok({ lines, normals: out, info: Uint16Array.from(info.value), count: n });
}
