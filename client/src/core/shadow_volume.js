// Light-independent shadow volumes derived from a decoded tile primitive
// (docs/tile-format.md "Shadow volumes"): the twin of derive_shadow_volumes in
// tiler/src/derive/shadow_volumes.cpp, step for step, so that the browser draws
// the volume the OSMesa renderer draws. The form (Brennan, ShaderX 2002;
// McGuire et al. 2003): every vertex carries the normal of its one face; the
// caster's faces are the caps, every edge between faces of different normals
// gets a degenerate quad. Only closed, consistently oriented 2-manifold
// buildings cast (welded by exact position, else on a 1 mm grid). No GL.

import { KeyTable } from './hash_weld.js';

const WELD = 0.001; // m: the repair grid (ShadowOptions::weld)

// llround: half away from zero, as the C++ weld rounds
const llround = (x) => (x < 0 ? -Math.round(-x) : Math.round(x));

// Welded ids of one building's triangles tris[0..n) (ids in order of first appearance);
// snap 0 welds identical floats only. Returns {w (3 per triangle), rep (a vertex per id)}.
const weldTable = new KeyTable(3);
const vertexTable = new KeyTable(4);

function weld(posBits, positions, indices, tris, n, snap) {
  const table = weldTable.reset(3 * n);
  const w = new Uint32Array(3 * n);
  const rep = new Uint32Array(3 * n);
  const k = new Uint32Array(3);
  for (let t = 0; t < n; t++) {
    for (let j = 0; j < 3; j++) {
      const v = indices[3 * tris[t] + j];
      if (snap > 0) {
        for (let c = 0; c < 3; c++) k[c] = llround(positions[3 * v + c] / snap) >>> 0;
      } else {
        k[0] = posBits[3 * v]; k[1] = posBits[3 * v + 1]; k[2] = posBits[3 * v + 2];
      }
      const before = table.count;
      const id = table.id(k);
      if (table.count > before) rep[id] = v;
      w[3 * t + j] = id;
    }
  }
  return { w, rep, count: table.count };
}

// Drops triangles that welding made degenerate (their two remaining edges cancel):
// returns how many are left, compacting w and tris in place.
function dropDegenerate(w, tris, n) {
  let j = 0;
  for (let t = 0; t < n; t++) {
    const a = w[3 * t], b = w[3 * t + 1], c = w[3 * t + 2];
    if (a === b || b === c || a === c) continue;
    w[3 * j] = a; w[3 * j + 1] = b; w[3 * j + 2] = c;
    tris[j++] = tris[t];
  }
  return j;
}

// Half-edges sorted by (lo, hi, tri), as keys ((lo·W + hi)·T + tri)·2 + forward (below
// 2^53 for any building a tile can hold); null unless every undirected edge is used
// exactly twice, once in each direction.
function manifoldEdges(w, n, nw) {
  if (n === 0) return null;
  const he = new Float64Array(3 * n);
  for (let t = 0; t < n; t++) {
    for (let k = 0; k < 3; k++) {
      const a = w[3 * t + k], b = w[3 * t + (k + 1) % 3];
      he[3 * t + k] = a < b ? ((a * nw + b) * n + t) * 2 + 1 : ((b * nw + a) * n + t) * 2;
    }
  }
  he.sort();
  const pair = (x) => Math.floor(x / (2 * n)); // lo·W + hi
  for (let i = 0; i < he.length; i += 2) {
    const x = he[i], y = he[i + 1];
    if (pair(x) !== pair(y) || x % 2 === y % 2) return null;
    if (i + 2 < he.length && pair(he[i + 2]) === pair(x)) return null;
  }
  return he;
}

// Growable typed output.
class Out {
  constructor(n) { this.positions = new Float32Array(3 * n); this.normals = new Float32Array(3 * n); this.ids = new Float32Array(n); this.count = 0; }
  push(p, o, n, no, f) {
    if (this.count === this.ids.length) {
      const grow = (a, k) => { const b = new a.constructor(a.length * 2 || k); b.set(a); return b; };
      this.positions = grow(this.positions, 3); this.normals = grow(this.normals, 3); this.ids = grow(this.ids, 1);
    }
    const i = this.count++;
    this.positions[3 * i] = p[o]; this.positions[3 * i + 1] = p[o + 1]; this.positions[3 * i + 2] = p[o + 2];
    this.normals[3 * i] = n[no]; this.normals[3 * i + 1] = n[no + 1]; this.normals[3 * i + 2] = n[no + 2];
    this.ids[i] = f;
    return i;
  }
}

class Indices {
  constructor(n) { this.a = new Uint32Array(n); this.n = 0; }
  push(v) {
    if (this.n === this.a.length) { const b = new Uint32Array(this.a.length * 2 || 16); b.set(this.a); this.a = b; }
    this.a[this.n++] = v;
  }
}

// positions, normals (Float32Array xyz), featureIds (per vertex), indices (triangles)
// → {positions, normals (each vertex's face normal), featureIds, indices, vertexCount,
// casters, repaired, leftOut, quads}.
export function deriveShadowVolume({ positions, normals, featureIds, indices }) {
  const posBits = new Uint32Array(positions.buffer, positions.byteOffset, positions.length);
  const nt = indices.length / 3;
  // triangles by building, in feature id order (a counting sort keeps index order)
  let nf = 0;
  for (let t = 0; t < nt; t++) nf = Math.max(nf, featureIds[indices[3 * t]] + 1);
  const start = new Uint32Array(nf + 1);
  for (let t = 0; t < nt; t++) start[featureIds[indices[3 * t]] + 1]++;
  for (let f = 0; f < nf; f++) start[f + 1] += start[f];
  const byFeature = new Uint32Array(nt);
  const fill = start.slice(0, nf);
  for (let t = 0; t < nt; t++) byFeature[fill[featureIds[indices[3 * t]]]++] = t;

  const out = new Out(positions.length / 3);
  const tri = new Indices(indices.length * 2);
  const stats = { casters: 0, repaired: 0, leftOut: 0, quads: 0 };
  const key = new Uint32Array(4);
  for (let f = 0; f < nf; f++) {
    const n0 = start[f + 1] - start[f];
    if (n0 === 0) continue;
    let tris = byFeature.slice(start[f], start[f + 1]);
    let { w, rep, count } = weld(posBits, positions, indices, tris, n0, 0);
    let n = dropDegenerate(w, tris, n0);
    let he = manifoldEdges(w, n, count);
    let repaired = false;
    if (!he) {
      tris = byFeature.slice(start[f], start[f + 1]);
      ({ w, rep, count } = weld(posBits, positions, indices, tris, n0, WELD));
      n = dropDegenerate(w, tris, n0);
      he = manifoldEdges(w, n, count);
      repaired = !!he;
    }
    if (!he) { stats.leftOut++; continue; }
    stats.casters++;
    if (repaired) stats.repaired++;
    // face normal per triangle: the mesh's flat normal when it agrees with the
    // winding, else the geometric one (float differences, double products, as in C++)
    const fn = new Float32Array(3 * n);
    const f32 = Math.fround;
    for (let t = 0; t < n; t++) {
      const p0 = 3 * rep[w[3 * t]], p1 = 3 * rep[w[3 * t + 1]], p2 = 3 * rep[w[3 * t + 2]];
      const e10 = f32(positions[p1] - positions[p0]), e11 = f32(positions[p1 + 1] - positions[p0 + 1]), e12 = f32(positions[p1 + 2] - positions[p0 + 2]);
      const e20 = f32(positions[p2] - positions[p0]), e21 = f32(positions[p2 + 1] - positions[p0 + 1]), e22 = f32(positions[p2 + 2] - positions[p0 + 2]);
      const c0 = e11 * e22 - e12 * e21;
      const c1 = e12 * e20 - e10 * e22;
      const c2 = e10 * e21 - e11 * e20;
      const len = Math.sqrt(c0 * c0 + c1 * c1 + c2 * c2);
      const m = 3 * indices[3 * tris[t]];
      const dot = len > 0 ? (c0 * normals[m] + c1 * normals[m + 1] + c2 * normals[m + 2]) / len : 1;
      if (dot > 0.9999 || len === 0) { fn[3 * t] = normals[m]; fn[3 * t + 1] = normals[m + 1]; fn[3 * t + 2] = normals[m + 2]; }
      else { fn[3 * t] = c0 / len; fn[3 * t + 1] = c1 / len; fn[3 * t + 2] = c2 / len; }
    }
    const fnBits = new Uint32Array(fn.buffer);
    // output vertices by (welded id, normal bits)
    const verts = vertexTable.reset(3 * n + 4 * he.length);
    const vid = new Int32Array(3 * n + 4 * he.length);
    const vertex = (wid, t) => {
      key[0] = wid; key[1] = fnBits[3 * t]; key[2] = fnBits[3 * t + 1]; key[3] = fnBits[3 * t + 2];
      const before = verts.count;
      const id = verts.id(key);
      if (verts.count > before) vid[id] = out.push(positions, 3 * rep[wid], fn, 3 * t, f);
      return vid[id];
    };
    for (let t = 0; t < n; t++) {
      for (let k = 0; k < 3; k++) tri.push(vertex(w[3 * t + k], t));
    }
    for (let i = 0; i < he.length; i += 2) {
      // x is the half-edge of face 1 running a → b; y of face 2 runs b → a
      const fwd = he[i] % 2 === 1;
      const x = fwd ? he[i] : he[i + 1], y = fwd ? he[i + 1] : he[i];
      const t1 = Math.floor(x / 2) % n, t2 = Math.floor(y / 2) % n;
      if (fn[3 * t1] === fn[3 * t2] && fn[3 * t1 + 1] === fn[3 * t2 + 1] && fn[3 * t1 + 2] === fn[3 * t2 + 2]) continue;
      const pr = Math.floor(x / (2 * n));
      const a = Math.floor(pr / count), b = pr % count;
      const a1 = vertex(a, t1), b1 = vertex(b, t1), a2 = vertex(a, t2), b2 = vertex(b, t2);
      tri.push(b1); tri.push(a1); tri.push(a2); tri.push(b1); tri.push(a2); tri.push(b2);
      stats.quads++;
    }
  }
  return {
    positions: out.positions.slice(0, 3 * out.count),
    normals: out.normals.slice(0, 3 * out.count),
    featureIds: out.ids.slice(0, out.count),
    indices: tri.a.slice(0, tri.n),
    vertexCount: out.count,
    ...stats,
  };
}
