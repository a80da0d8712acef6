// Stylized strokes on synthetic scenes with analytic edges (strokes_scenes.mjs),
// drawn by the OSMesa runner (merian-render-bench --scene): edge accuracy
// (precision/recall of stroke pixels vs the visible principal edges projected
// analytically, 2 px tolerance), temporal stability under a camera path with jitter
// on (stroke pixels reprojected with the analytic depth), and silhouettes decided
// per frame on a cube and a cylinder (count of drawn edges from known views).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { buildDir } from '../support/paths.mjs';
import {
  bench, scenePrisms, prismParts, camera, project, pixelRay, rayEnter, renderStrokes, strokesStyle,
  groundTruthMask, matchedFraction,
} from './strokes_scenes.mjs';

const skip = !existsSync(bench) && `not built: ${bench}`;
const STROKE = 0.25;  // alpha above which a pixel counts as stroke
const outDir = path.join(buildDir, 'test-output', 'strokes');

function lookAtView(eye, target, fov = 45) {
  const d = [0, 1, 2].map((k) => target[k] - eye[k]);
  const l = Math.hypot(...d);
  return { eye, heading: (Math.atan2(d[0], d[1]) * 180) / Math.PI, pitch: (Math.asin(d[2] / l) * 180) / Math.PI, fov };
}

// Measured on this machine (OSMesa llvmpipe), then rounded down: see the report.
const BOUNDS = { precision: 0.98, recall: 0.97, flip: 0.015 };  // measured 0.994, 0.988, 0.0037

export function accuracy({ scene, view, W, H, style }) {
  const prisms = scenePrisms(scene).map((p) => prismParts(p));
  const cam = camera(view, W, H);
  const edges = prisms.flatMap((p) => p.edges.filter((e) => !e.smooth));
  const gt = groundTruthMask(prisms, edges, cam);
  const alpha = renderStrokes({ scene, view, width: W, height: H, style });
  const drawn = Uint8Array.from(alpha, (a) => (a > STROKE ? 1 : 0));
  return { precision: matchedFraction(drawn, gt, W, H, 2), recall: matchedFraction(gt, drawn, W, H, 2), drawn };
}

test('edge accuracy: stroke pixels vs analytically projected visible box edges', { skip, timeout: 120000 }, () => {
  const W = 320, H = 240;
  const view = { eye: [10, -160, 80], heading: 5, pitch: -25, fov: 45 };
  const r = accuracy({ scene: 'boxes', view, W, H, style: strokesStyle() });
  mkdirSync(outDir, { recursive: true });
  writeFileSync(path.join(outDir, 'accuracy.json'), JSON.stringify({ precision: r.precision, recall: r.recall }, null, 2));
  console.log(`strokes accuracy: precision ${r.precision.fraction.toFixed(4)} of ${r.precision.n} stroke px, recall ${r.recall.fraction.toFixed(4)} of ${r.recall.n} edge px`);
  assert.ok(r.recall.n > 500 && r.precision.n > 500, 'the scene shows edges and strokes');
  assert.ok(r.precision.fraction >= BOUNDS.precision, `precision ${r.precision.fraction}`);
  assert.ok(r.recall.fraction >= BOUNDS.recall, `recall ${r.recall.fraction}`);
});

test('temporal stability: few stroke pixels flip along a camera path (jitter on)', { skip, timeout: 180000 }, () => {
  const W = 320, H = 240;
  const prisms = scenePrisms('boxes').map((p) => prismParts(p));
  const style = strokesStyle();
  const views = Array.from({ length: 5 }, (_, i) => ({ eye: [10 + 0.8 * i, -160 + 0.5 * i, 80 - 0.3 * i], heading: 5 + 0.2 * i, pitch: -25 + 0.1 * i, fov: 45 }));
  const frames = views.map((view) => ({ view, cam: camera(view, W, H), alpha: renderStrokes({ scene: 'boxes', view, width: W, height: H, style }) }));
  // Reproject frame i's stroke pixels (analytic depth) into frame i+1; a pixel flips
  // when frame i+1 has no stroke within 1 px of where it lands.
  let considered = 0, flipped = 0;
  for (let i = 0; i + 1 < frames.length; i++) {
    const a = frames[i], b = frames[i + 1];
    for (let y = 0; y < H; y++) for (let x = 0; x < W; x++) {
      if (a.alpha[y * W + x] <= STROKE) continue;
      const { o, d } = pixelRay(a.cam, x, y);
      let t = Infinity;
      for (const p of prisms) t = Math.min(t, rayEnter(p.planes, o, d));
      if (!Number.isFinite(t)) continue;  // over the background beside a silhouette
      const q = project(b.cam, [0, 1, 2].map((k) => o[k] + d[k] * t));
      if (!q) continue;
      const X = Math.floor(q[0]), Y = Math.floor(q[1]);
      if (X < 1 || Y < 1 || X >= W - 1 || Y >= H - 1) continue;
      considered++;
      let hit = false;
      for (let dy = -1; dy <= 1 && !hit; dy++) for (let dx = -1; dx <= 1 && !hit; dx++) hit = b.alpha[(Y + dy) * W + X + dx] > STROKE;
      if (!hit) flipped++;
    }
  }
  const fraction = flipped / considered;
  mkdirSync(outDir, { recursive: true });
  writeFileSync(path.join(outDir, 'stability.json'), JSON.stringify({ considered, flipped, fraction }, null, 2));
  console.log(`strokes stability: ${flipped} of ${considered} reprojected stroke px flip (${(100 * fraction).toFixed(2)} %)`);
  assert.ok(considered > 1000);
  assert.ok(fraction <= BOUNDS.flip, `${(100 * fraction).toFixed(2)} % flip`);
});

// Drawn edges: the stroke alpha at the projected midpoint of each edge (jitter off).
function drawnEdges(scene, view, W, H, creases) {
  const [prism] = scenePrisms(scene).map((p) => prismParts(p));
  const cam = camera(view, W, H);
  const style = strokesStyle({ creases, count: 1, length_jitter: 0, tilt: 0, wobble: 0, width: 2, min_length: 0, cull_length: 0, class_texture: [1, 1, 1, 1, 1, 1, 1, 1] });
  const alpha = renderStrokes({ scene, view, width: W, height: H, style });
  const facing = (n, q) => n[0] * (view.eye[0] - q[0]) + n[1] * (view.eye[1] - q[1]) + n[2] * (view.eye[2] - q[2]) > 0;
  let drawn = 0, silhouettes = 0, frontCreases = 0;
  for (const e of prism.edges) {
    const m = [0, 1, 2].map((k) => (e.p0[k] + e.p1[k]) / 2);
    const fa = facing(e.na, m), fb = facing(e.nb, m);
    if (fa !== fb) silhouettes++;
    else if (fa && !e.smooth) frontCreases++;
    const p = project(cam, m);
    if (!p) continue;
    let a = 0;  // within 1 px: the midpoint may fall on the stroke's rim
    for (let dy = -1; dy <= 1; dy++) for (let dx = -1; dx <= 1; dx++) a = Math.max(a, alpha[(Math.floor(p[1]) + dy) * W + Math.floor(p[0]) + dx]);
    if (a > 0.5) drawn++;
  }
  return { drawn, silhouettes, frontCreases };
}

test('silhouettes per frame: cube and cylinder from known views', { skip, timeout: 120000 }, () => {
  const W = 640, H = 480;
  // Cube seen over a corner from above: 6 outline edges are silhouettes, the 3 edges
  // meeting at the near top corner are creases between front faces.
  const cubeView = lookAtView([45, -55, 45], [0, 0, 8]);
  const cubeSil = drawnEdges('cube', cubeView, W, H, 0);
  assert.deepEqual([cubeSil.silhouettes, cubeSil.frontCreases], [6, 3], 'analytic counts of the view');
  assert.equal(cubeSil.drawn, 6, 'silhouettes only');
  assert.equal(drawnEdges('cube', cubeView, W, H, 1).drawn, 9, 'silhouettes and front creases');
  // 16-sided tower from the side and above: 2 vertical silhouette seams, the far half
  // of the top rim and the near half of the bottom rim; the other seams stay undrawn.
  const cylView = lookAtView([0, -70, 40], [0, 0, 10]);
  const cyl = drawnEdges('cylinder', cylView, W, H, 0);
  console.log(`silhouettes: cube ${cubeSil.drawn}/${cubeSil.silhouettes}, cylinder ${cyl.drawn}/${cyl.silhouettes}`);
  assert.equal(cyl.silhouettes, 2 + 8 + 8);
  assert.equal(cyl.drawn, cyl.silhouettes);
});
