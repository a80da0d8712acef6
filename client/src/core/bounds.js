// 3D Tiles bounding volumes (box, sphere, region; 3D Tiles 1.1 §"Bounding volumes")
// turned into oriented boxes in the root frame, plus the distance and frustum
// tests the traversal needs.
import { ok, fail } from './result.js';
import { transformPoint, transformDirection, invert } from './mat4.js';

// WGS84 (NIMA TR8350.2): geodetic degrees/metres → ECEF metres.
const WGS84_A = 6378137.0;
const WGS84_F = 1 / 298.257223563;
const WGS84_E2 = WGS84_F * (2 - WGS84_F);
export function geodeticToEcef(lonRad, latRad, h) {
  const sl = Math.sin(latRad), cl = Math.cos(latRad);
  const n = WGS84_A / Math.sqrt(1 - WGS84_E2 * sl * sl);
  return [(n + h) * cl * Math.cos(lonRad), (n + h) * cl * Math.sin(lonRad), (n * (1 - WGS84_E2) + h) * sl];
}

// Parses tile.boundingVolume into {center, axes: [a0, a1, a2]} (half-axis vectors)
// in the root frame. toRoot: the tile's frame → root frame; rootInverse: ECEF →
// root frame (only regions need it, since regions are always in ECEF terms).
export function orientedBox(bv, toRoot, rootInverse, what) {
  if (!bv || typeof bv !== 'object') return fail(`${what}: boundingVolume missing`);
  const finite = (a, n) => Array.isArray(a) && a.length === n && a.every(Number.isFinite);
  if (bv.box !== undefined) {
    if (!finite(bv.box, 12)) return fail(`${what}: boundingVolume.box must be 12 finite numbers`);
    const b = bv.box;
    return ok({
      center: transformPoint(toRoot, [b[0], b[1], b[2]]),
      axes: [transformDirection(toRoot, b.slice(3, 6)), transformDirection(toRoot, b.slice(6, 9)), transformDirection(toRoot, b.slice(9, 12))],
    });
  }
  if (bv.sphere !== undefined) {
    if (!finite(bv.sphere, 4) || bv.sphere[3] < 0) return fail(`${what}: boundingVolume.sphere must be 4 finite numbers, radius ≥ 0`);
    const s = bv.sphere;
    // Scale the radius by the largest axis scale of the transform.
    const scale = Math.max(...[[1, 0, 0], [0, 1, 0], [0, 0, 1]].map((d) => Math.hypot(...transformDirection(toRoot, d))));
    const r = s[3] * scale;
    return ok({ center: transformPoint(toRoot, s.slice(0, 3)), axes: [[r, 0, 0], [0, r, 0], [0, 0, r]] });
  }
  if (bv.region !== undefined) {
    const r = bv.region;
    if (!finite(r, 6) || r[0] > r[2] || r[1] > r[3] || r[4] > r[5]) return fail(`${what}: boundingVolume.region must be [west, south, east, north, minH, maxH] radians/metres`);
    if (!rootInverse) return fail(`${what}: region bounding volume needs an invertible root transform`);
    // Axis-aligned box (root frame) around corners and edge midpoints of the region.
    const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
    for (const lon of [r[0], (r[0] + r[2]) / 2, r[2]]) {
      for (const lat of [r[1], (r[1] + r[3]) / 2, r[3]]) {
        for (const h of [r[4], r[5]]) {
          const p = transformPoint(rootInverse, geodeticToEcef(lon, lat, h));
          for (let c = 0; c < 3; c++) { min[c] = Math.min(min[c], p[c]); max[c] = Math.max(max[c], p[c]); }
        }
      }
    }
    const half = [0, 1, 2].map((c) => (max[c] - min[c]) / 2);
    return ok({ center: [0, 1, 2].map((c) => (max[c] + min[c]) / 2), axes: [[half[0], 0, 0], [0, half[1], 0], [0, 0, half[2]]] });
  }
  return fail(`${what}: boundingVolume has no box, sphere or region`);
}

// Inverse of an affine 4x4 or null.
export function invertOrNull(m) {
  return m ? invert(m) : null;
}

const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

// Distance from point p to the oriented box (0 inside). Exact for orthogonal axes.
export function distanceToBox(box, p) {
  const d = [p[0] - box.center[0], p[1] - box.center[1], p[2] - box.center[2]];
  let sq = 0;
  for (const a of box.axes) {
    const len = Math.hypot(a[0], a[1], a[2]);
    if (len === 0) {
      continue;
    }
    const t = Math.abs(dot(d, a) / len);
    if (t > len) sq += (t - len) * (t - len);
  }
  // Degenerate (flat) axes: distance along the missing direction is covered by the
  // others only if they span space; add the residual component otherwise.
  return Math.sqrt(sq + residualSquared(box, d));
}

function residualSquared(box, d) {
  const zeroAxes = box.axes.filter((a) => Math.hypot(a[0], a[1], a[2]) === 0).length;
  if (zeroAxes === 0) return 0;
  let r = [...d];
  for (const a of box.axes) {
    const len2 = dot(a, a);
    if (len2 === 0) continue;
    const k = dot(r, a) / len2;
    r = [r[0] - k * a[0], r[1] - k * a[1], r[2] - k * a[2]];
  }
  return dot(r, r);
}

// True unless the box lies fully outside one frustum plane.
export function boxIntersectsFrustum(box, planes) {
  for (const p of planes) {
    const dist = p[0] * box.center[0] + p[1] * box.center[1] + p[2] * box.center[2] + p[3];
    const r = box.axes.reduce((s, a) => s + Math.abs(p[0] * a[0] + p[1] * a[1] + p[2] * a[2]), 0);
    if (dist < -r) return false;
  }
  return true;
}

export function boxRadius(box) {
  return Math.hypot(...box.axes.map((a) => Math.hypot(a[0], a[1], a[2])));
}
