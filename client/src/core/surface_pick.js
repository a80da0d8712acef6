// Which surface (docs/tile-format.md "Surface tags": ground, wall, roof) of one
// feature a ray meets first. No GL: the viewer casts the picking pixel's ray in the
// root frame; the tile's triangles are brought there by its content matrix.
import { SURFACE_NAMES } from './glb.js';

// The ray through CSS pixel (x, y) of a camera frame (camera.js cameraAt) in the
// root frame: {origin, direction}, direction not normalised.
export function pixelRay(frame, x, y, cssWidth, cssHeight) {
  const ndcX = (2 * x) / cssWidth - 1;
  const ndcY = 1 - (2 * y) / cssHeight;
  const t = Math.tan(((frame.fov ?? 45) * Math.PI) / 360);
  const aspect = frame.width / frame.height;
  const d = [0, 1, 2].map((k) => frame.forward[k] + frame.right[k] * ndcX * t * aspect + frame.up[k] * ndcY * t);
  return { origin: frame.eye, direction: d };
}

// Surface name of feature `featureId`'s nearest triangle along the ray, or null (no
// surface tags, or the ray misses the feature). content: parseGlb's value; matrix:
// tile-local glTF → root frame (column-major).
export function surfaceAlongRay(content, matrix, featureId, ray) {
  if (!content || !content.surfaces || !content.featureIds) return null;
  const { positions, indices, featureIds, surfaces } = content;
  const at = (i) => {
    const x = positions[3 * i], y = positions[3 * i + 1], z = positions[3 * i + 2];
    return [0, 1, 2].map((r) => matrix[r] * x + matrix[4 + r] * y + matrix[8 + r] * z + matrix[12 + r]);
  };
  const o = ray.origin, d = ray.direction;
  let best = Infinity, tag = null;
  for (let t = 0; t < indices.length; t += 3) {
    const i0 = indices[t];
    if (featureIds[i0] !== featureId) continue;
    // Möller–Trumbore, both sides (a ray may hit the far side of a thin wall first)
    const a = at(i0), b = at(indices[t + 1]), c = at(indices[t + 2]);
    const e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]], e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    const p = [d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2], d[0] * e2[1] - d[1] * e2[0]];
    const det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
    if (Math.abs(det) < 1e-12) continue;
    const s = [o[0] - a[0], o[1] - a[1], o[2] - a[2]];
    const u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) / det;
    if (u < 0 || u > 1) continue;
    const q = [s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2], s[0] * e1[1] - s[1] * e1[0]];
    const v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
    if (v < 0 || u + v > 1) continue;
    const dist = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
    if (dist > 0 && dist < best) { best = dist; tag = surfaces[i0]; }
  }
  return tag === null ? null : SURFACE_NAMES[tag] ?? null;
}
