#!/usr/bin/env node
// Shadows benchmark (issue 5), speed against accuracy, after scripts/bench/shadows.sh
// has run the OSMesa measurements (tests/server/shadow_bench.h): adds the browser's
// ms per frame (Chromium SwiftShader, the viewer's measureFrames) for the same
// methods — none, ground only, volumes, both — sun elevations and Helsinki view, and
// the shadow-volume bytes per building of the tiles; writes <out>/shadows.json and
// draws <out>/shadows.svg (ms per frame vs IoU against the ray-cast truth).
// The browser runs the same shaders and passes (its pictures agree with OSMesa's to
// < 1 %: tests/e2e/reference.test.mjs), so its points carry the OSMesa IoU of the
// same method and elevation.
//   node scripts/bench/shadows.mjs <box.json> <helsinki.json> <out dir> [--frames N] [--no-browser]
// Env: MERIAN_BUILD_DIR, MERIAN_HELSINKI_TILESET (tests/support/paths.mjs).
import { mkdirSync, readFileSync, readdirSync, writeFileSync, renameSync, mkdtempSync, cpSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { helsinkiTileset, repoRoot } from '../../tests/support/paths.mjs';
import { REFERENCE_CAMERA } from '../../tests/e2e/reference_view.mjs';
import { scatter } from './svg_chart.mjs';
import { median } from './support.mjs';

const [boxFile, helsinkiFile, outDir] = process.argv.slice(2);
if (!boxFile || !helsinkiFile || !outDir) {
  console.error('usage: node scripts/bench/shadows.mjs box.json helsinki.json OUT_DIR [--frames N] [--no-browser]');
  process.exit(2);
}
const arg = (k, d) => (process.argv.includes(k) ? process.argv[process.argv.indexOf(k) + 1] : d);
const frames = Number(arg('--frames', 4));
const withBrowser = !process.argv.includes('--no-browser');
const box = JSON.parse(readFileSync(boxFile, 'utf8'));
const helsinki = JSON.parse(readFileSync(helsinkiFile, 'utf8'));
const tileset = helsinkiTileset();

// ---- shadow-volume bytes per building: buffer views that only the volume uses, over the
// features of every tile. Since the readers derive the volume from the drawn primitive
// (docs/tile-format.md "Shadow volumes"), that is a volume mesh's own Draco buffer where a
// tile still has one (a marked primitive of a mesh no node draws), else nothing.
function volumeBytes(dir) {
  let bytes = 0, features = 0, derived = 0;
  for (const f of readdirSync(dir, { recursive: true }).filter((f) => String(f).endsWith('.glb'))) {
    const b = readFileSync(path.join(dir, String(f)));
    const json = JSON.parse(b.subarray(20, 20 + b.readUInt32LE(12)).toString('utf8'));
    const drawn = new Set((json.nodes ?? []).map((n) => n.mesh));
    for (const [mi, mesh] of (json.meshes ?? []).entries()) {
      for (const p of mesh.primitives) {
        const draco = p.extensions?.KHR_draco_mesh_compression;
        if (!p.extensions?.MERIAN_shadow_volume) continue;
        if (drawn.has(mi)) ++derived;
        else if (draco) bytes += json.bufferViews[draco.bufferView].byteLength;
      }
    }
    features += json.extensions?.EXT_structural_metadata?.propertyTables?.[0]?.count ?? 0;
  }
  return { bytes, features, derived_tiles: derived, per_building: features ? bytes / features : null };
}
const volumes = volumeBytes(tileset);
console.log(`shadow volumes: ${volumes.bytes} B over ${volumes.features} buildings = ${volumes.per_building?.toFixed(1)} B/building ` +
  `(${volumes.derived_tiles} tiles derive theirs from the drawn primitive)`);

// ---- browser ms/frame: the Helsinki rows' view and sun, each method
let browser = [];
if (withBrowser) {
  const { startServer } = await import('../../tests/support/server.mjs');
  const { launchBrowser } = await import('../../tests/support/browser.mjs');
  const tmp = mkdtempSync(path.join(os.tmpdir(), 'merian-bench-shadows-'));
  cpSync(path.join(repoRoot, 'config', 'styles'), tmp, { recursive: true });
  const base = JSON.parse(readFileSync(path.join(repoRoot, 'config', 'styles', 'default.json'), 'utf8'));
  const [W, H] = [640, 480];
  const server = await startServer({ tilesets: { helsinki: tileset }, args: ['--styles-dir', tmp] });
  const context = await launchBrowser({ viewport: { width: W + 40, height: H + 40 }, deviceScaleFactor: 1 });
  try {
    const page = await context.newPage();
    const q = new URLSearchParams({ tileset: 'helsinki', style: 'default', w: String(W), h: String(H),
      ...Object.fromEntries(Object.entries(REFERENCE_CAMERA).map(([k, v]) => [k, String(v)])) });
    await page.goto(`${server.url}/?${q}`);
    await page.waitForFunction(() => window.merianViewer && typeof window.merianViewer.whenIdle === 'function', null, { timeout: 60000 });
    await page.evaluate(() => window.merianViewer.whenIdle());
    const az = (helsinki.sun_azimuth * Math.PI) / 180;
    for (const row of helsinki.rows) {
      const el = (row.elevation * Math.PI) / 180;
      const style = structuredClone(base);
      style.light = { direction: [Math.sin(az) * Math.cos(el), Math.cos(az) * Math.cos(el), Math.sin(el)] };
      style.shadows = { volumes: row.method === 'volumes' || row.method === 'both' ? 1 : 0,
        ground: row.method === 'ground' || row.method === 'both' ? 1 : 0 };
      const runs = await page.evaluate(async ([s, n]) => {
        const r = window.merianViewer.setStyle(s);
        if (!r.ok) throw new Error(r.error);
        await window.merianViewer.whenIdle();
        window.merianViewer.measureFrames(1);  // warm-up
        return Array.from({ length: 3 }, () => window.merianViewer.measureFrames(n));
      }, [style, frames]);
      const ms = median(runs);
      browser.push({ elevation: row.elevation, method: row.method, ms_per_frame: ms, iou: row.iou });
      console.log(`browser el ${row.elevation} ${row.method}: ${ms.toFixed(1)} ms/frame`);
    }
  } finally {
    await context.close();
    await server.stop();
  }
}

// ---- summary: per method, the median over elevations
const summary = {};
for (const [runner, rows] of [['osmesa_helsinki', helsinki.rows], ['browser_helsinki', browser], ['osmesa_boxes', box.rows]]) {
  for (const m of ['none', 'ground', 'volumes', 'both']) {
    const r = rows.filter((x) => x.method === m);
    if (r.length) (summary[runner] ??= {})[m] = { median_ms_per_frame: median(r.map((x) => x.ms_per_frame)), median_iou: median(r.map((x) => x.iou)) };
  }
}
const doc = {
  load: os.loadavg()[0], frames,
  scenes: { boxes: box.scene, helsinki: helsinki.scene, browser: 'same view, Chromium SwiftShader, 640x480' },
  shadow_volume_bytes: volumes, summary,
  rows: { osmesa_boxes: box.rows, osmesa_helsinki: helsinki.rows, browser_helsinki: browser },
};
mkdirSync(outDir, { recursive: true });
const write = (file, text) => { writeFileSync(`${file}.tmp`, text); renameSync(`${file}.tmp`, file); };
write(path.join(outDir, 'shadows.json'), JSON.stringify(doc, null, 2) + '\n');

const colors = { 'OSMesa none': '#bbb', 'OSMesa ground': '#e9a', 'OSMesa volumes': '#6ae', 'OSMesa both': '#7c7',
  'browser none': '#555', 'browser ground': '#a36', 'browser volumes': '#036', 'browser both': '#060' };
const points = [
  ...helsinki.rows.map((r) => ({ x: r.ms_per_frame, y: r.iou, label: `${r.elevation}°`, series: `OSMesa ${r.method}` })),
  ...browser.map((r) => ({ x: r.ms_per_frame, y: r.iou, label: `${r.elevation}°`, series: `browser ${r.method}` })),
];
write(path.join(outDir, 'shadows.svg'), scatter({
  title: `Shadows on Helsinki, 640×480: ms per frame vs IoU (load ${doc.load.toFixed(1)})`,
  xLabel: 'ms per frame', yLabel: 'IoU vs ray-cast truth', points, colors,
}));
for (const [runner, s] of Object.entries(summary))
  for (const [m, v] of Object.entries(s)) console.log(`${runner.padEnd(17)} ${m.padEnd(8)} ${v.median_ms_per_frame.toFixed(1).padStart(7)} ms  IoU ${v.median_iou.toFixed(3)}`);
console.log(`bench/shadows: ${path.join(outDir, 'shadows.json')} ${path.join(outDir, 'shadows.svg')}`);
