// MERIAN_npr_edges (docs/tile-format.md): per principal edge its two decoded
// vertices (the CESIUM_primitive_outline pairs, then the smooth seams), both
// adjacent face normals, class and seed — derived from the decoded primitive, step
// for step as derive_edge_records (tiler/src/derive/edge_records.cpp) does for the
// C++ reader, in float32 arithmetic like the C++. No GL.
import { ok, fail } from './result.js';
import { KeyTable } from './hash_weld.js';

export const EDGE_CLASSES = ['ridge', 'hip', 'valley', 'eave', 'wall_corner', 'footprint', 'border', 'verge'];

// info bits: class 0-2, smooth (silhouette only) 3, seed 4-15.
export const edgeClass = (info) => info & 7;
export const edgeSmooth = (info) => (info >> 3) & 1;
export const edgeSeed = (info) => info >> 4;

const f32 = Math.fround;
const F03 = f32(0.3), F014 = f32(0.14), F1E4 = f32(1e-4);
const dot3 = (a, i, b, j) => f32(f32(f32(a[i] * b[j]) + f32(a[i + 1] * b[j + 1])) + f32(a[i + 2] * b[j + 2]));
const SMOOTH_MIN_DEGREES = 1; // below that a seam is a triangulation diagonal

// FNV-1a 32 over the source id's UTF-8 bytes, mixed with the edge index (murmur3 fmix).
const utf8 = new TextEncoder();
export function seedOf(sourceId, k) {
  let h = 2166136261;
  for (const ch of utf8.encode(sourceId)) h = Math.imul(h ^ ch, 16777619) >>> 0;
  h = (h ^ Math.imul(k, 0x9E3779B9)) >>> 0;
  h = (h ^ (h >>> 16)) >>> 0;
  h = Math.imul(h, 0x85EBCA6B) >>> 0;
  h = (h ^ (h >>> 13)) >>> 0;
  h = Math.imul(h, 0xC2B2AE35) >>> 0;
  return (h ^ (h >>> 16)) >>> 0;
}

// Class from the geometry (glTF y up): roof n.y > 0.3, bottom < -0.3, else wall.
function classify(pos, a, b, N, na, nb, border, tb) {
  if (border) return 6;
  const kind = (o) => (N[o + 1] > F03 ? 2 : N[o + 1] < -F03 ? 0 : 1);
  const ka = kind(na), kb = kind(nb);
  const d = [f32(pos[3 * b] - pos[3 * a]), f32(pos[3 * b + 1] - pos[3 * a + 1]), f32(pos[3 * b + 2] - pos[3 * a + 2])];
  const len = f32(Math.sqrt(dot3(d, 0, d, 0)));
  const horizontal = len > 0 && f32(Math.abs(d[1]) / len) < F014; // within 8°
  if (ka === 0 || kb === 0) return 5;
  if (ka === 1 && kb === 1) return 4;
  if (ka === 2 && kb === 2) {
    // concave when the other face's far corner lies in front of this face's plane
    const e = [f32(pos[tb] - pos[3 * a]), f32(pos[tb + 1] - pos[3 * a + 1]), f32(pos[tb + 2] - pos[3 * a + 2])];
    if (dot3(N, na, e, 0) > f32(F1E4 * len)) return 2;
    return horizontal ? 0 : 1;
  }
  return horizontal ? 3 : 7;
}

// positions, normals (Float32Array xyz), featureIds, indices, outline (pairs),
// sourceIds (per feature) → Result<{lines, normals (6 per edge: face A, face B), info, count}>.
export function deriveNprEdges({ positions, normals, featureIds, indices, outline, sourceIds }, what = 'glb') {
  const w = `${what} MERIAN_npr_edges`;
  if (!normals) return fail(`${w}: the primitive has no NORMAL`);
  if (!featureIds) return fail(`${w}: the primitive has no _FEATURE_ID_0`);
  const nv = positions.length / 3;
  const bits = new Uint32Array(positions.buffer, positions.byteOffset, positions.length);
  // weld by (feature, exact position), ids in the sorted order of those keys (as the C++
  // sorts them): dedupe by hash, then sort the distinct keys only
  const table = new KeyTable(4, nv);
  const key = new Uint32Array(4);
  const first = new Uint32Array(nv);
  for (let v = 0; v < nv; v++) {
    key[0] = featureIds[v]; key[1] = bits[3 * v]; key[2] = bits[3 * v + 1]; key[3] = bits[3 * v + 2];
    first[v] = table.id(key);
  }
  const K = table.keys;
  const order = new Uint32Array(table.count).map((_, i) => i);
  order.sort((x, y) => K[4 * x] - K[4 * y] || K[4 * x + 1] - K[4 * y + 1] || K[4 * x + 2] - K[4 * y + 2] || K[4 * x + 3] - K[4 * y + 3]);
  const rank = new Uint32Array(table.count);
  for (let i = 0; i < order.length; i++) rank[order[i]] = i;
  const weld = new Uint32Array(nv);
  for (let v = 0; v < nv; v++) weld[v] = rank[first[v]];
  const W = Math.max(1, order.length), I = Math.max(1, indices.length);
  // half-edges as keys (wa·W + wb)·I + tri, sorted: (wa, wb, tri) order
  const list = [];
  for (let t = 0; t + 2 < indices.length; t += 3) {
    for (let k = 0; k < 3; k++) {
      let wa = weld[indices[t + k]], wb = weld[indices[t + (k + 1) % 3]];
      if (wa === wb) continue;
      if (wa > wb) { const x = wa; wa = wb; wb = x; }
      list.push((wa * W + wb) * I + t);
    }
  }
  const keys = Float64Array.from(list).sort();
  const pairOf = (j) => Math.floor(keys[j] / I);
  const hwa = (j) => Math.floor(pairOf(j) / W), hwb = (j) => pairOf(j) % W, htri = (j) => keys[j] % I;
  const lowerBound = (pair) => {
    const target = pair * I;
    let lo = 0, hi = keys.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (keys[mid] < target) lo = mid + 1; else hi = mid;
    }
    return lo;
  };
  const group = (wa, wb) => {
    if (wa > wb) { const x = wa; wa = wb; wb = x; }
    const pair = wa * W + wb;
    const lo = lowerBound(pair);
    let hi = lo;
    while (hi < keys.length && pairOf(hi) === pair) ++hi;
    return [lo, hi];
  };
  const third = (tri, wa, wb) => {
    for (let k = 0; k < 3; k++) {
      const v = indices[tri + k];
      if (weld[v] !== wa && weld[v] !== wb) return 3 * v;
    }
    return 3 * indices[tri];
  };
  const holds = (tri, a, b) => {
    const t0 = indices[tri], t1 = indices[tri + 1], t2 = indices[tri + 2];
    return (t0 === a || t1 === a || t2 === a) && (t0 === b || t1 === b || t2 === b);
  };
  const normalOf = (tri) => 3 * indices[tri];
  const nFeatures = sourceIds.length;
  const perFeature = new Uint32Array(nFeatures + 1);
  const used = new Uint8Array(keys.length);
  const lines = [];
  const nA = [], nB = [], info = [];
  const add = (a, b, triA, other, smooth) => {
    const na = normalOf(triA);
    const nb = other !== null ? normalOf(htri(other)) : na;
    const tb = other !== null ? third(htri(other), weld[a], weld[b]) : -1;
    const cls = classify(positions, a, b, normals, na, nb, other === null, tb);
    const f = featureIds[a];
    const sid = f < nFeatures ? sourceIds[f] : '';
    const k = perFeature[Math.min(f, nFeatures)]++;
    const seed = seedOf(sid ?? '', k) & 0xfff;
    nA.push(na); nB.push(nb);
    info.push(cls | (smooth ? 8 : 0) | (seed << 4));
  };
  // outline edges: face A a triangle holding the pair itself, face B the other triangle
  // of the seam (for a non-manifold seam the most different one)
  for (let i = 0; i + 1 < outline.length; i += 2) {
    const a = outline[i], b = outline[i + 1];
    if (a >= nv || b >= nv) return fail(`${w}: edge ${i / 2} index ≥ vertex count ${nv}`);
    const [lo, hi] = group(weld[a], weld[b]);
    let fa = -1;
    for (let j = lo; j < hi; j++) {
      used[j] = 1;
      if (fa < 0 && holds(htri(j), a, b)) fa = j;
    }
    if (fa < 0) fa = lo !== hi ? lo : -1;
    let fb = null;
    let best = 2;
    for (let j = lo; j < hi; j++) {
      if (j === fa) continue;
      const dd = fa >= 0 ? dot3(normals, normalOf(htri(fa)), normals, normalOf(htri(j))) : 0;
      if (dd < best) best = dd, fb = j;
    }
    lines.push(a, b);
    add(a, b, fa >= 0 ? htri(fa) : 0, fb, false);
  }
  // smooth seams: manifold, not outline, dihedral at least SMOOTH_MIN_DEGREES
  const cosMin = f32(Math.cos((SMOOTH_MIN_DEGREES * Math.PI) / 180));
  for (let i = 0; i < keys.length;) {
    let j = i + 1;
    const pi = pairOf(i);
    while (j < keys.length && pairOf(j) === pi) ++j;
    if (j - i === 2 && !used[i] && dot3(normals, normalOf(htri(i)), normals, normalOf(htri(i + 1))) < cosMin) {
      const wa = hwa(i), wb = hwb(i), t = htri(i);
      let a = 0, b = 0;
      for (let k = 0; k < 3; k++) {
        const v = indices[t + k];
        if (weld[v] === wa) a = v;
        if (weld[v] === wb) b = v;
      }
      lines.push(a, b);
      add(a, b, t, i + 1, true);
    }
    i = j;
  }
  const n = info.length;
  const out = new Float32Array(6 * n);
  for (let e = 0; e < n; e++) {
    for (let q = 0; q < 3; q++) { out[6 * e + q] = normals[nA[e] + q]; out[6 * e + 3 + q] = normals[nB[e] + q]; }
  }
  return ok({ lines: Uint32Array.from(lines), normals: out, info: Uint16Array.from(info), count: n });
}
