// The box of a tests/data/facades/window_cases.json case as a decoded primitive
// (glTF y up, flat normals, surface tags), for tests/client/facades.test.mjs;
// tests/tiler/facades.test.cpp builds the same one.
export function caseMesh(c) {
  const [w, d] = c.size;
  const positions = [], normals = [], surfaces = [], indices = [];
  const face = (pts, n, tag) => {
    const base = positions.length / 3;
    for (const p of pts) { positions.push(...p); normals.push(...n); surfaces.push(tag); }
    for (let i = 1; i + 1 < pts.length; i++) indices.push(base, base + i, base + i + 1);
  };
  const e = c.eave, r = c.ridge;
  face([[0, 0, 0], [w, 0, 0], [w, e, 0], [0, e, 0]], [0, 0, -1], 1);
  face(r ? [[w, 0, 0], [w, 0, d], [w, e, d], [w, r, d / 2], [w, e, 0]] : [[w, 0, 0], [w, 0, d], [w, e, d], [w, e, 0]], [1, 0, 0], 1);
  face([[w, 0, d], [0, 0, d], [0, e, d], [w, e, d]], [0, 0, 1], 1);
  face(r ? [[0, 0, d], [0, 0, 0], [0, e, 0], [0, r, d / 2], [0, e, d]] : [[0, 0, d], [0, 0, 0], [0, e, 0], [0, e, d]], [-1, 0, 0], 1);
  face([[0, 0, 0], [0, 0, d], [w, 0, d], [w, 0, 0]], [0, -1, 0], 0);
  if (r) {
    const s = Math.hypot(d / 2, r - e);
    face([[0, e, 0], [w, e, 0], [w, r, d / 2], [0, r, d / 2]], [0, (d / 2) / s, -(r - e) / s], 2);
    face([[0, r, d / 2], [w, r, d / 2], [w, e, d], [0, e, d]], [0, (d / 2) / s, (r - e) / s], 2);
  } else {
    face([[0, e, 0], [0, e, d], [w, e, d], [w, e, 0]], [0, 1, 0], 2);
  }
  const n = positions.length / 3;
  return {
    positions: Float32Array.from(positions), normals: Float32Array.from(normals), featureIds: new Float32Array(n),
    surfaces: Uint8Array.from(surfaces), indices: Uint32Array.from(indices),
    levels: [c.levels], sourceIds: ['way/1'], doors: [c.doors.flat()],
  };
}
