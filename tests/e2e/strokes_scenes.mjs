// Analytic twins of merian-render-bench's synthetic scenes (--scene boxes|cube|
// cylinder, server/src/render/bench_scenes.cpp and bench_main.cpp): convex prisms
// in the root frame (z up), their principal edges, ray casting for visibility and
// depth, projection to pixels (origin top-left) — the ground truth of the stroke tests.
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync, mkdtempSync, rmSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { PNG } from 'pngjs';
import { cameraAt } from '../../client/src/core/camera.js';
import { buildDir, repoRoot } from '../support/paths.mjs';

export const bench = path.join(buildDir, 'server', 'src', 'render', 'merian-render-bench');

const ngon = (n, r) => Array.from({ length: n }, (_, k) => {
  const a = (2 * Math.PI * (k + 0.5)) / n;
  return [r * Math.cos(a), r * Math.sin(a)];
});

export function scenePrisms(scene) {
  if (scene === 'cube') return [{ fp: ngon(4, 10 * Math.SQRT2), h: 20 }];
  if (scene === 'cylinder') return [{ fp: ngon(16, 10), h: 20 }];
  return [0, 1, 2, 3, 4].map((i) => {
    const x0 = i * 30 - 70, x1 = x0 + 20, y0 = (i % 2) * 25 - 10, y1 = y0 + 20;
    return { fp: [[x0, y0], [x1, y0], [x1, y1], [x0, y1]], h: 10 + 12 * i };
  });
}

// Planes {n, d} (n·x = d, n outward) and edges {p0, p1, na, nb, smooth} of a prism.
export function prismParts({ fp, h }, creaseDeg = 30) {
  const n = fp.length;
  const walls = fp.map((a, k) => {
    const b = fp[(k + 1) % n];
    const dx = b[0] - a[0], dy = b[1] - a[1], l = Math.hypot(dx, dy);
    const nn = [dy / l, -dx / l, 0];
    return { n: nn, d: nn[0] * a[0] + nn[1] * a[1] };
  });
  const planes = [...walls, { n: [0, 0, 1], d: h }, { n: [0, 0, -1], d: 0 }];
  const edges = [];
  const cosC = Math.cos((creaseDeg * Math.PI) / 180);
  fp.forEach((p, k) => {
    const a = walls[(k + n - 1) % n].n, b = walls[k].n;
    edges.push({ p0: [p[0], p[1], 0], p1: [p[0], p[1], h], na: b, nb: a, smooth: a[0] * b[0] + a[1] * b[1] > cosC, kind: 'seam' });
  });
  fp.forEach((a, k) => {
    const b = fp[(k + 1) % n];
    edges.push({ p0: [a[0], a[1], h], p1: [b[0], b[1], h], na: walls[k].n, nb: [0, 0, 1], smooth: false, kind: 'top' });
    edges.push({ p0: [a[0], a[1], 0], p1: [b[0], b[1], 0], na: walls[k].n, nb: [0, 0, -1], smooth: false, kind: 'bottom' });
  });
  return { planes, edges };
}

// Cyrus–Beck: entry parameter of o + t·d into a convex polyhedron, or Infinity.
export function rayEnter(planes, o, d) {
  let t0 = -Infinity, t1 = Infinity;
  for (const { n, d: dd } of planes) {
    const den = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
    const num = dd - (n[0] * o[0] + n[1] * o[1] + n[2] * o[2]);
    if (Math.abs(den) < 1e-12) { if (num < 0) return Infinity; continue; }
    const t = num / den;
    if (den < 0) t0 = Math.max(t0, t); else t1 = Math.min(t1, t);
    if (t0 > t1) return Infinity;
  }
  return t0 >= 0 ? t0 : Infinity;
}

export function camera(view, w, h) {
  return cameraAt(view, w, h);
}

// Root-frame point → [x, y (top-down), depth] pixels, or null behind the eye.
export function project(cam, p) {
  const m = cam.clip;
  const x = m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12];
  const y = m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13];
  const w = m[3] * p[0] + m[7] * p[1] + m[11] * p[2] + m[15];
  if (w <= 1e-6) return null;
  return [(x / w * 0.5 + 0.5) * cam.width, (1 - (y / w * 0.5 + 0.5)) * cam.height, w];
}

// The ray through pixel centre (px, py top-down).
export function pixelRay(cam, px, py) {
  const ndcX = ((px + 0.5) / cam.width) * 2 - 1, ndcY = 1 - ((py + 0.5) / cam.height) * 2;
  const t = Math.tan((cam.fov * Math.PI) / 360);
  const a = cam.width / cam.height;
  const d = [0, 1, 2].map((k) => cam.forward[k] + cam.right[k] * ndcX * t * a + cam.up[k] * ndcY * t);
  return { o: cam.eye, d };
}

export function visible(prisms, eye, q) {
  const d = [q[0] - eye[0], q[1] - eye[1], q[2] - eye[2]];
  const len = Math.hypot(...d);
  for (const p of prisms) if (rayEnter(p.planes, eye, d) < 1 - 0.02 / len) return false;
  return true;
}

// Renders the scene with merian-render-bench and returns the strokes alpha (0..1 per pixel).
export function renderStrokes({ scene, view, width, height, style }) {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'merian-strokes-'));
  try {
    const stylePath = path.join(dir, 'style.json');
    writeFileSync(stylePath, JSON.stringify(style));
    execFileSync(bench, ['--boxes', path.join(dir, 'out.png'), '--scene', scene, '--size', `${width}x${height}`,
      '--style', stylePath, '--strokes-alpha', path.join(dir, 'alpha.png'),
      '--eye', view.eye.join(','), '--heading', String(view.heading), '--pitch', String(view.pitch), '--fov', String(view.fov ?? 45)]);
    const png = PNG.sync.read(readFileSync(path.join(dir, 'alpha.png')));
    const a = new Float32Array(width * height);
    for (let i = 0; i < a.length; i++) a[i] = png.data[4 * i] / 255;
    return a;
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

export function strokesStyle(patch = {}) {
  const s = JSON.parse(readFileSync(path.join(repoRoot, 'config', 'styles', 'strokes.json'), 'utf8'));
  s.strokes = { ...s.strokes, ...patch };
  return s;
}

// Visible principal edges as a pixel mask (samples every ≤ 0.25 px on screen).
export function groundTruthMask(prisms, edges, cam) {
  const { width: W, height: H } = cam;
  const mask = new Uint8Array(W * H);
  for (const e of edges) {
    const a = project(cam, e.p0), b = project(cam, e.p1);
    if (!a || !b) continue;
    const steps = Math.max(2, Math.ceil(Math.hypot(b[0] - a[0], b[1] - a[1]) * 4));
    for (let s = 0; s <= steps; s++) {
      const t = s / steps;
      const q = [0, 1, 2].map((k) => e.p0[k] + (e.p1[k] - e.p0[k]) * t);
      const p = project(cam, q);
      if (!p) continue;
      const x = Math.floor(p[0]), y = Math.floor(p[1]);
      if (x < 0 || y < 0 || x >= W || y >= H) continue;
      if (visible(prisms, cam.eye, q)) mask[y * W + x] = 1;
    }
  }
  return mask;
}

// Fraction of pixels of `a` that have a pixel of `b` within radius r (Euclidean).
export function matchedFraction(a, b, W, H, r) {
  let n = 0, hit = 0;
  const rr = Math.ceil(r);
  for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) {
    if (!a[y * W + x]) continue;
    n++;
    let found = false;
    for (let dy = -rr; dy <= rr && !found; dy++) for (let dx = -rr; dx <= rr && !found; dx++) {
      if (dx * dx + dy * dy > r * r) continue;
      const X = x + dx, Y = y + dy;
      if (X >= 0 && Y >= 0 && X < W && Y < H && b[Y * W + X]) found = true;
    }
    if (found) hit++;
  }
  return { n, fraction: n ? hit / n : 1 };
}
