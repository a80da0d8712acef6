// Façade parameters derived from a decoded primitive (docs/tile-format.md "Façades"),
// step for step as derive_facades (tiler/src/derive/facades.cpp, merian/facade.h)
// does for the C++ reader, in float32 like the C++: per wall face its length and the
// along-wall coordinate from its vertices, per building its floors from its wall
// height and `levels`, bays from the wall length, doors at the nearest wall.
// tests/data/facades/window_cases.json holds the cases both readers run. No GL.
import { KeyTable } from './hash_weld.js';
import { seedOf } from './npr_edges.js';

// The documented rule (docs/tile-format.md "Façades"; FacadeRule in merian/facade.h).
export const FACADE_RULE = Object.freeze({ storey: 3.0, bay: 3.0, minBay: 2.0, minHeight: 2.0 });

const f32 = Math.fround;
// C++ std::lround: halves away from zero
const lround = (x) => (x < 0 ? -Math.round(-x) : Math.round(x));

export function facadeFloors(levels, wallHeight, rule = FACADE_RULE) {
  if (!(wallHeight >= rule.minHeight)) return 0;
  if (levels > 0) return levels;
  return Math.max(1, lround(wallHeight / rule.storey));
}

export function facadeBays(length, rule = FACADE_RULE) {
  if (!(length >= rule.minBay)) return 0;
  return Math.max(1, lround(length / rule.bay));
}

// The property table's `entrances` of one row as decodePropertyTable gives it (an
// array of [x, z] INT16 decimetres, docs/tile-format.md "Façades") as [x, z, ...] in
// metres (the float of d / 10); an element that is not two integers within ±32767 is
// left out, a row that is not an array has none (entrance_metres in
// tiler/src/derive/facades.cpp; shared cases tests/data/facades/entrance_cases.json).
export function entranceMetres(row) {
  const out = [];
  if (!Array.isArray(row)) return out;
  const decimetres = (v) => Number.isInteger(v) && v >= -32767 && v <= 32767;
  for (const e of row) {
    if (Array.isArray(e) && e.length === 2 && decimetres(e[0]) && decimetres(e[1])) out.push(Math.fround(e[0] / 10), Math.fround(e[1] / 10));
  }
  return out;
}

export const wallWindows = (w) => w.floors * w.bays - (w.door && w.floors > 0 && w.bays > 0 ? 1 : 0);

// positions, normals (Float32Array xyz, glTF y up), featureIds, surfaces (null: walls
// are the vertical triangles), indices, levels and sourceIds per feature, doors per
// feature ([x, z, ...] in the tile frame) → {vertex (8 per vertex), features (7 per
// feature), walls [{feature, length, floors, bays, floorHeight, door}]}.
export function deriveFacades({ positions, normals, featureIds, surfaces = null, indices, levels = [], sourceIds = [], doors = [] }, rule = FACADE_RULE) {
  const nv = positions.length / 3;
  const vertex = new Float32Array(8 * nv);
  let nf = levels.length;
  for (let v = 0; v < nv; v++) nf = Math.max(nf, featureIds[v] + 1);
  const box = new Float32Array(6 * nf);
  for (let f = 0; f < nf; f++) for (let c = 0; c < 3; c++) { box[6 * f + c] = Infinity; box[6 * f + 3 + c] = -Infinity; }
  for (let v = 0; v < nv; v++) {
    const o = 6 * featureIds[v];
    for (let c = 0; c < 3; c++) {
      const x = positions[3 * v + c];
      if (x < box[o + c]) box[o + c] = x;
      if (x > box[o + 3 + c]) box[o + 3 + c] = x;
    }
  }

  // wall faces: wall triangles joined through vertices of the same feature, exact
  // position and normal
  const pb = new Uint32Array(positions.buffer, positions.byteOffset, positions.length);
  const nb = new Uint32Array(normals.buffer, normals.byteOffset, normals.length);
  const table = new KeyTable(7, Math.max(16, nv));
  const keyOf = new Int32Array(nv).fill(-1);
  const parent = [];
  const k7 = new Uint32Array(7);
  const key = (v) => {
    if (keyOf[v] >= 0) return keyOf[v];
    k7[0] = featureIds[v];
    for (let c = 0; c < 3; c++) { k7[1 + c] = pb[3 * v + c]; k7[4 + c] = nb[3 * v + c]; }
    const id = table.id(k7);
    if (id === parent.length) parent.push(id);
    keyOf[v] = id;
    return id;
  };
  const find = (a) => {
    while (parent[a] !== a) { parent[a] = parent[parent[a]]; a = parent[a]; }
    return a;
  };
  const wallTris = [];
  for (let t = 0; 3 * t + 2 < indices.length; t++) {
    const a = indices[3 * t];
    const wall = surfaces ? surfaces[a] === 1 : Math.abs(normals[3 * a + 1]) < f32(0.1);
    if (!wall) continue;
    wallTris.push(t);
    const ka = key(a), kb = key(indices[3 * t + 1]), kc = key(indices[3 * t + 2]);
    parent[find(kb)] = find(ka);
    parent[find(kc)] = find(ka);
  }
  const wallOf = new Int32Array(parent.length).fill(-1);
  const walls = [];
  const seen = new Uint8Array(nv);
  for (const t of wallTris) {
    const root = find(keyOf[indices[3 * t]]);
    if (wallOf[root] < 0) {
      const a = indices[3 * t];
      const len = f32(Math.hypot(normals[3 * a], normals[3 * a + 2]));
      wallOf[root] = walls.length;
      let nx = 0, nz = 0;
      if (len > 0.5) { nx = f32(normals[3 * a] / len); nz = f32(normals[3 * a + 2] / len); }
      walls.push({ feature: featureIds[a], nx, nz, d: f32(f32(nx * positions[3 * a]) + f32(nz * positions[3 * a + 2])),
        u0: Infinity, u1: -Infinity, top: -Infinity, door: -1, vertices: [] });
    }
    const w = walls[wallOf[root]];
    for (let k = 0; k < 3; k++) {
      const v = indices[3 * t + k];
      if (seen[v]) continue;
      seen[v] = 1;
      w.vertices.push(v);
      const u = alongWall(w, positions[3 * v], positions[3 * v + 2]);
      if (u < w.u0) w.u0 = u;
      if (u > w.u1) w.u1 = u;
      if (positions[3 * v + 1] > w.top) w.top = positions[3 * v + 1];
    }
  }

  // the walls reach the eaves: the lowest top of the walls long enough for a bay
  const eave = new Float64Array(nf).fill(Infinity), eaveAny = new Float64Array(nf).fill(Infinity);
  for (const w of walls) {
    if (w.nx === 0 && w.nz === 0) continue;
    eaveAny[w.feature] = Math.min(eaveAny[w.feature], w.top);
    if (f32(w.u1 - w.u0) >= rule.minBay) eave[w.feature] = Math.min(eave[w.feature], w.top);
  }
  const floors = new Int32Array(nf), floorH = new Float32Array(nf), seed = new Float32Array(nf);
  const features = new Float32Array(7 * nf);
  for (let f = 0; f < nf; f++) {
    const top = eave[f] < Infinity ? eave[f] : eaveAny[f];
    const base = box[6 * f + 1];
    if (top < Infinity && base < Infinity) {
      const h = top - base;
      floors[f] = facadeFloors(f < levels.length ? levels[f] : -1, h, rule);
      floorH[f] = floors[f] ? h / floors[f] : 0;
    }
    if (f < sourceIds.length) seed[f] = (seedOf(String(sourceIds[f] ?? ''), 0) & 0xffff) / 65536;
    for (let c = 0; c < 6; c++) features[7 * f + c] = Number.isFinite(box[6 * f + c]) ? box[6 * f + c] : 0;
    features[7 * f + 6] = floorH[f];
  }

  // doors: each entrance to the nearest wall of its building within 1 m, one per wall
  const HALF_DOOR = 0.6;
  for (let f = 0; f < doors.length && f < nf; f++) {
    const d = doors[f] || [];
    for (let k = 0; k + 1 < d.length; k += 2) {
      let best = 1, at = null;
      for (const w of walls) {
        if (w.feature !== f || (w.nx === 0 && w.nz === 0)) continue;
        const u = alongWall(w, d[k], d[k + 1]);
        const plane = Math.abs(f32(f32(f32(w.nx * d[k]) + f32(w.nz * d[k + 1])) - w.d));
        const off = f32(plane + Math.max(0, f32(w.u0 - u), f32(u - w.u1)));
        if (off < best) { best = off; at = w; }
      }
      if (!at || at.door >= 0 || f32(at.u1 - at.u0) < 2 * HALF_DOOR) continue;
      const u = f32(alongWall(at, d[k], d[k + 1]) - at.u0);
      at.door = Math.min(Math.max(u, HALF_DOOR), f32(f32(at.u1 - at.u0) - HALF_DOOR));
    }
  }

  const out = [];
  for (const w of walls) {
    if (w.nx === 0 && w.nz === 0) continue;
    const length = f32(w.u1 - w.u0);
    const bays = facadeBays(length, rule);
    const bay = bays ? f32(length / bays) : 0;
    const base = box[6 * w.feature + 1];
    for (const v of w.vertices) {
      const o = 8 * v;
      vertex[o] = f32(alongWall(w, positions[3 * v], positions[3 * v + 2]) - w.u0);
      vertex[o + 1] = f32(positions[3 * v + 1] - base);
      vertex[o + 2] = bay;
      vertex[o + 3] = floorH[w.feature];
      vertex[o + 4] = floors[w.feature];
      vertex[o + 5] = w.door;
      vertex[o + 6] = length;
      vertex[o + 7] = seed[w.feature];
    }
    out.push({ feature: w.feature, length, floors: floors[w.feature], bays, floorHeight: floorH[w.feature], door: w.door >= 0 });
  }
  return { vertex, features, walls: out };
}

// along the wall: the horizontal tangent (-nz, nx) of its outward normal
const alongWall = (w, x, z) => f32(f32(-w.nz * x) + f32(w.nx * z));
