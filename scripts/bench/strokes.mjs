#!/usr/bin/env node
// Edges benchmark (issue 4): ms/frame at 1280×720 over Helsinki (bird's-eye view of
// tests/e2e/reference_view.mjs) for no edges / image-space edge map / stylized
// strokes / both, in OSMesa (merian-render-bench) and in the browser (Chromium
// SwiftShader, the viewer's measureFrames); edge precision/recall of each on the box
// scene with analytic edges (tests/e2e/strokes_scenes.mjs, 2 px tolerance); stroke
// quads left after importance culling vs total for the Helsinki view.
// Writes <build>/bench/strokes.json and strokes.svg (ms/frame vs F1).
//   node scripts/bench/strokes.mjs [--frames N] [--no-browser]
// Env: MERIAN_BUILD_DIR, MERIAN_HELSINKI_TILESET (tests/support/paths.mjs).
import { execFileSync } from 'node:child_process';
import { cpSync, existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import draco3d from 'draco3d';
import { PNG } from 'pngjs';
import { helsinkiTileset, repoRoot } from '../../tests/support/paths.mjs';
import { REFERENCE_CAMERA } from '../../tests/e2e/reference_view.mjs';
import { bench, scenePrisms, prismParts, camera, groundTruthMask, matchedFraction } from '../../tests/e2e/strokes_scenes.mjs';
import { parseGlb } from '../../client/src/core/glb.js';
import { cameraFromGeodetic, multiply } from '../../client/src/core/camera.js';
import { edgeClass, edgeSmooth } from '../../client/src/core/npr_edges.js';
import { cameraArgs, requireTileset, writeBenchJson } from './support.mjs';

const arg = (k, d) => (process.argv.includes(k) ? process.argv[process.argv.indexOf(k) + 1] : d);
const frames = Number(arg('--frames', 8));
const withBrowser = !process.argv.includes('--no-browser');
const tileset = requireTileset(helsinkiTileset());
if (!existsSync(bench)) throw new Error(`not built: ${bench}`);

const base = JSON.parse(readFileSync(path.join(repoRoot, 'config', 'styles', 'strokes.json'), 'utf8'));
const VARIANTS = {
  none: { edges: 0, strokes: 0 },
  image: { edges: 0.9, strokes: 0 },
  strokes: { edges: 0, strokes: 1 },
  both: { edges: 0.35, strokes: 1 },
};
const variant = (name) => {
  const s = structuredClone(base);
  s.name = `bench-${name}`;
  s.edges.strength = VARIANTS[name].edges;
  s.strokes.weight = VARIANTS[name].strokes;
  return s;
};
const tmp = mkdtempSync(path.join(os.tmpdir(), 'merian-bench-strokes-'));
const stylesDir = path.join(tmp, 'styles');
mkdirSync(stylesDir);
for (const n of Object.keys(VARIANTS)) writeFileSync(path.join(stylesDir, `bench-${n}.json`), JSON.stringify(variant(n)));

const cam = REFERENCE_CAMERA;
const W = 1280, H = 720;
const camArgs = cameraArgs(cam);

// ---- OSMesa ms/frame
const osmesa = {};
for (const n of Object.keys(VARIANTS)) {
  const out = JSON.parse(execFileSync(bench, ['--tileset', tileset, ...camArgs, '--size', `${W}x${H}`, '--frames', String(frames),
    '--style', path.join(stylesDir, `bench-${n}.json`)], { encoding: 'utf8' }));
  osmesa[n] = out.results[0].median_ms_rgba;
  console.log(`osmesa ${n}: ${osmesa[n].toFixed(1)} ms/frame`);
}

// ---- browser ms/frame
let browser = null;
if (withBrowser) {
  const { startServer } = await import('../../tests/support/server.mjs');
  const { launchBrowser } = await import('../../tests/support/browser.mjs');
  cpSync(path.join(repoRoot, 'config', 'styles'), stylesDir, { recursive: true });
  const server = await startServer({ tilesets: { helsinki: tileset }, args: ['--styles-dir', stylesDir] });
  const context = await launchBrowser({ viewport: { width: W + 40, height: H + 40 }, deviceScaleFactor: 1 });
  try {
    const page = await context.newPage();
    const q = new URLSearchParams({ tileset: 'helsinki', style: 'bench-both', w: String(W), h: String(H), ...Object.fromEntries(Object.entries(cam).map(([k, v]) => [k, String(v)])) });
    await page.goto(`${server.url}/?${q}`);
    await page.waitForFunction(() => window.merianViewer && typeof window.merianViewer.whenIdle === 'function', null, { timeout: 60000 });
    await page.evaluate(() => window.merianViewer.whenIdle());
    browser = {};
    for (const n of Object.keys(VARIANTS)) {
      browser[n] = await page.evaluate(async ([s, k]) => {
        const r = window.merianViewer.setStyle(s);
        if (!r.ok) throw new Error(r.error);
        await window.merianViewer.whenIdle();
        window.merianViewer.measureFrames(1);
        return window.merianViewer.measureFrames(k);
      }, [variant(n), Math.max(3, Math.ceil(frames / 2))]);
      console.log(`browser ${n}: ${browser[n].toFixed(1)} ms/frame`);
    }
  } finally {
    await context.close();
    await server.stop();
  }
}

// ---- precision/recall on the box scene (analytic edges), per variant
const BW = 320, BH = 240;
const view = { eye: [10, -160, 80], heading: 5, pitch: -25, fov: 45 };
const prisms = scenePrisms('boxes').map((p) => prismParts(p));
const gt = groundTruthMask(prisms, prisms.flatMap((p) => p.edges), camera(view, BW, BH));
const readMask = (file, thr) => {
  const png = PNG.sync.read(readFileSync(file));
  return Uint8Array.from({ length: BW * BH }, (_, i) => (png.data[4 * i] / 255 > thr ? 1 : 0));
};
const accuracy = {};
for (const n of ['image', 'strokes', 'both']) {
  const sf = path.join(tmp, 's.png'), ef = path.join(tmp, 'e.png');
  execFileSync(bench, ['--boxes', path.join(tmp, 'b.png'), '--size', `${BW}x${BH}`, '--style', path.join(stylesDir, `bench-${n}.json`),
    '--strokes-alpha', sf, '--edges-mask', ef, '--eye', view.eye.join(','), '--heading', String(view.heading), '--pitch', String(view.pitch)]);
  const s = readMask(sf, 0.25), e = readMask(ef, 0.5);
  const drawn = Uint8Array.from(s, (v, i) => (n === 'image' ? e[i] : n === 'strokes' ? v : v | e[i]));
  const p = matchedFraction(drawn, gt, BW, BH, 2).fraction, r = matchedFraction(gt, drawn, BW, BH, 2).fraction;
  accuracy[n] = { precision: p, recall: r, f1: (2 * p * r) / (p + r) };
  console.log(`accuracy ${n}: precision ${p.toFixed(3)}, recall ${r.toFixed(3)}`);
}
accuracy.none = { precision: null, recall: 0, f1: 0 };

// ---- stroke quads after importance culling (the strokes.vert tests, on the CPU)
const selected = JSON.parse(execFileSync(bench, ['--tileset', tileset, ...camArgs, '--size', `${W}x${H}`, '--select'], { encoding: 'utf8' })).selected;
const ts = JSON.parse(readFileSync(path.join(tileset, 'tileset.json'), 'utf8'));
const transforms = new Map();
(function walk(t, m) {
  const mm = t.transform ? multiply(m, t.transform) : m;
  if (t.content) transforms.set(t.content.uri, mm);
  for (const c of t.children || []) walk(c, mm);
})({ ...ts.root, transform: undefined }, [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
const Y_UP = [1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1];
const fc = cameraFromGeodetic(cam, ts.root.transform, W, H);
const st = base.strokes;
const draco = await draco3d.createDecoderModule();
let total = 0, kept = 0, middleOnly = 0;
for (const uri of selected) {
  const r = parseGlb(readFileSync(path.join(tileset, uri)), { draco });
  if (!r.ok || !r.value.nprEdges) continue;
  const mv = multiply(fc.view, multiply(transforms.get(uri), Y_UP));
  const e = r.value.nprEdges, pos = r.value.positions;
  const tp = (p) => [0, 1, 2].map((k) => mv[k] * p[0] + mv[4 + k] * p[1] + mv[8 + k] * p[2] + mv[12 + k]);
  const tn = (n) => [0, 1, 2].map((k) => mv[k] * n[0] + mv[4 + k] * n[1] + mv[8 + k] * n[2]);
  const P = fc.projection;
  const screen = (q) => { const w = -q[2]; return [((P[0] * q[0]) / w * 0.5 + 0.5) * W, ((P[5] * q[1]) / w * 0.5 + 0.5) * H]; };
  for (let i = 0; i < e.count; i++) {
    total += st.count;
    const q0 = tp(pos.subarray(3 * e.lines[2 * i], 3 * e.lines[2 * i] + 3)), q1 = tp(pos.subarray(3 * e.lines[2 * i + 1], 3 * e.lines[2 * i + 1] + 3));
    const mid = [0, 1, 2].map((k) => (q0[k] + q1[k]) / 2);
    const f = [0, 1].map((k) => { const n = tn(e.normals.subarray(6 * i + 3 * k, 6 * i + 3 * k + 3)); return -(n[0] * mid[0] + n[1] * mid[1] + n[2] * mid[2]) > 0; });
    const cls = edgeClass(e.info[i]);
    if (!(cls === 6 || f[0] !== f[1] || (!edgeSmooth(e.info[i]) && st.creases > 0.5 && (f[0] || f[1])))) continue;
    if (q0[2] > -fc.near && q1[2] > -fc.near) continue;
    if (q0[2] > -fc.near || q1[2] > -fc.near) { kept += st.count; continue; }  // clipped: counted as kept
    const s0 = screen(q0), s1 = screen(q1);
    const len = Math.hypot(s1[0] - s0[0], s1[1] - s0[1]);
    const dist = Math.hypot(...mid);
    const fade = dist >= st.fade_end ? 0 : 1;
    if (fade === 0 || len <= st.cull_length) continue;
    if (s0[0] < -50 && s1[0] < -50 || s0[0] > W + 50 && s1[0] > W + 50 || s0[1] < -50 && s1[1] < -50 || s0[1] > H + 50 && s1[1] > H + 50) continue;
    kept += st.count;
    if (len < st.min_length) middleOnly += st.count;
  }
}
console.log(`stroke quads: ${kept} of ${total} drawn after culling (${middleOnly} middle only), ${selected.length} tiles`);

rmSync(tmp, { recursive: true, force: true });
const result = {
  camera: cam, width: W, height: H, frames,
  ms_per_frame: { osmesa, browser },
  accuracy_box_scene: accuracy,
  stroke_quads: { total, drawn: kept, middle_only: middleOnly, tiles: selected.length, note: 'drawn: facing/silhouette, near plane, screen length, distance, on screen (±50 px)' },
};
const out = writeBenchJson('strokes', result);
const outDir = path.dirname(out);

// ---- SVG: ms/frame (x) vs F1 (y), one point per variant and runner
const SW = 640, SH = 400, L = 70, R = 40, T = 40, B = 60;
const pts = [];
for (const [runner, ms] of [['osmesa', osmesa], ['browser', browser]]) if (ms) for (const n of Object.keys(VARIANTS)) pts.push({ runner, n, x: ms[n], y: accuracy[n].f1 });
const xmax = Math.ceil(Math.max(...pts.map((p) => p.x)) / 50) * 50;
const sx = (v) => L + (v / xmax) * (SW - L - R), sy = (v) => SH - B - v * (SH - T - B);
const el = [`<rect width="${SW}" height="${SH}" fill="white"/>`,
  `<text x="${SW / 2}" y="22" text-anchor="middle" font-size="15">Edges at ${W}×${H}: ms per frame vs edge F1 (2 px)</text>`];
for (let v = 0; v <= xmax; v += xmax / 5) el.push(`<line x1="${sx(v)}" y1="${T}" x2="${sx(v)}" y2="${SH - B}" stroke="#ddd"/><text x="${sx(v)}" y="${SH - B + 18}" text-anchor="middle" font-size="12">${v}</text>`);
for (let v = 0; v <= 1.001; v += 0.2) el.push(`<line x1="${L}" y1="${sy(v)}" x2="${SW - R}" y2="${sy(v)}" stroke="#ddd"/><text x="${L - 8}" y="${sy(v) + 4}" text-anchor="end" font-size="12">${v.toFixed(1)}</text>`);
el.push(`<text x="${SW / 2}" y="${SH - 15}" text-anchor="middle" font-size="13">ms per frame (median)</text>`);
el.push(`<text x="18" y="${SH / 2}" text-anchor="middle" font-size="13" transform="rotate(-90 18 ${SH / 2})">F1 of edge pixels</text>`);
for (const p of pts) {
  const c = p.runner === 'osmesa' ? '#1f5fa8' : '#c0392b';
  el.push(`<circle cx="${sx(p.x)}" cy="${sy(p.y)}" r="5" fill="${c}"/><text x="${sx(p.x) + 8}" y="${sy(p.y) - 6}" font-size="11" fill="${c}">${p.runner} ${p.n}</text>`);
}
const svg = path.join(outDir, 'strokes.svg');
writeFileSync(svg, `<svg xmlns="http://www.w3.org/2000/svg" width="${SW}" height="${SH}">${el.join('')}</svg>\n`);
console.log(`wrote ${out} and ${svg}`);
