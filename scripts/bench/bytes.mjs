#!/usr/bin/env node
// Tile bytes against accuracy, one point per encoding choice: Helsinki tiled with each
// choice of Draco position error, normal bits and encoder speed, then for each
//   - bytes per building (report.json counts.glb_bytes / buildings_out) and the encode
//     stage's time (timings_ms.encode);
//   - shadow IoU against the CPU ray-cast truth at sun elevations 60/30/10/3° (the
//     HelsinkiShadows benchmark of render_shadow_tests, OSMesa): the methods "volumes"
//     (stencil shadow volumes, charted) and "both" (volumes + ground shadows);
//   - the share of pixels that differ from the finest encoding's picture (pixelmatch,
//     threshold 0.1, as tests/e2e/reference.test.mjs) for the styles default and strokes
//     at the reference view (merian-render-bench, OSMesa, 512 × 512).
// Writes <build>/bench/bytes.json and draws <build>/bench/bytes.svg (bytes per building
// against pixels differing) and bytes_iou.svg (against the IoU at 10°).
//   node scripts/bench/bytes.mjs [--only NAME,...]
// Env: MERIAN_BUILD_DIR (tests/support/paths.mjs).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { PNG } from 'pngjs';
import pixelmatch from 'pixelmatch';
import { buildDir, repoRoot, tilerBin as tiler } from '../../tests/support/paths.mjs';
import { REFERENCE_CAMERA } from '../../tests/e2e/reference_view.mjs';
import { scatter } from './svg_chart.mjs';
import { cameraArgs, renderBench, writeBenchJson } from './support.mjs';

const INPUT = path.join(repoRoot, 'data/osm/Helsinki.osm.pbf');
const shadowTests = path.join(buildDir, 'tests', 'server', 'render_shadow_tests');
for (const bin of [tiler, shadowTests]) if (!existsSync(bin)) throw new Error(`not built: ${bin}`);
const bench = renderBench();

// The finest encoding is the reference the pictures are compared with; the default is
// what `merian-tiler` writes without options.
const CHOICES = [
  { name: 'finest', args: ['--position-bits', '20', '--normal-bits', '16'] },
  { name: 'default', args: [] },
  { name: 'position 1 cm', args: ['--position-error', '0.01'] },
  { name: 'position 5 cm', args: ['--position-error', '0.05'] },
  { name: 'position 25 cm', args: ['--position-error', '0.25'] },
  { name: 'normals 8 bits', args: ['--normal-bits', '8'] },
  { name: 'speed 5', args: ['--draco-speed', '5'] },
];
const onlyArg = process.argv.includes('--only') ? process.argv[process.argv.indexOf('--only') + 1].split(',') : null;
const choices = CHOICES.filter((c) => !onlyArg || c.name === 'finest' || onlyArg.includes(c.name));
const STYLES = ['default', 'strokes'];
const ELEVATIONS = ['60', '30', '10', '3'];  // printed in this order (object keys sort numerically)
const iouText = (iou) => ELEVATIONS.map((e) => iou[e].toFixed(4)).join(' / ');
const styleFile = (s) => path.join(repoRoot, 'config', 'styles', `${s}.json`);

const tmp = mkdtempSync(path.join(os.tmpdir(), 'merian-bytes-'));
const rows = [];
try {
  for (const [i, c] of choices.entries()) {
    const dir = path.join(tmp, `t${i}`);
    execFileSync(tiler, [INPUT, '-o', dir, '-q', ...c.args], { stdio: ['ignore', 'ignore', 'inherit'] });
    const report = JSON.parse(readFileSync(path.join(dir, 'report.json'), 'utf8'));
    const n = report.counts.buildings_out;
    const iouFile = path.join(tmp, `t${i}.iou.json`);
    execFileSync(shadowTests, ['--gtest_filter=HelsinkiShadows.Benchmark'], {
      env: { ...process.env, MERIAN_HELSINKI_TILESET: dir, MERIAN_SHADOW_BENCH_HELSINKI: iouFile },
      stdio: ['ignore', 'ignore', 'inherit'],
    });
    const iouRows = JSON.parse(readFileSync(iouFile, 'utf8')).rows;
    const iouOf = (method) => Object.fromEntries(iouRows.filter((r) => r.method === method).map((r) => [String(r.elevation), r.iou]));
    const iou = iouOf('volumes');
    const pictures = {};
    for (const s of STYLES) {
      const png = path.join(tmp, `t${i}.${s}.png`);
      execFileSync(bench, ['--tileset', dir, '--style', styleFile(s), ...cameraArgs(REFERENCE_CAMERA), '--size', '512x512', '--frames', '1', '--png', png], { stdio: ['ignore', 'ignore', 'inherit'] });
      pictures[s] = png;
    }
    rows.push({ name: c.name, args: c.args, buildings: n, glb_bytes: report.counts.glb_bytes, bytes_per_building: report.counts.glb_bytes / n,
      encode_ms: report.timings_ms.encode, shadow_iou_volumes: iou, shadow_iou_both: iouOf('both'), pictures });
    console.log(`${c.name.padEnd(16)} ${(report.counts.glb_bytes / n).toFixed(1)} B/building, encode ${report.timings_ms.encode.toFixed(0)} ms, volume IoU ${iouText(iou)}`);
  }
  // Pixels differing from the finest encoding, per style.
  const ref = rows[0];
  for (const r of rows) {
    r.pixels_differing = {};
    for (const s of STYLES) {
      const a = PNG.sync.read(readFileSync(ref.pictures[s]));
      const b = PNG.sync.read(readFileSync(r.pictures[s]));
      r.pixels_differing[s] = pixelmatch(a.data, b.data, null, a.width, a.height, { threshold: 0.1, includeAA: true }) / (a.width * a.height);
    }
  }
  for (const r of rows) delete r.pictures;
} finally {
  rmSync(tmp, { recursive: true, force: true });
}

const doc = { input: 'data/osm/Helsinki.osm.pbf', camera: REFERENCE_CAMERA, reference: 'finest', styles: STYLES, rows };
const out = writeBenchJson('bytes', doc);
console.log('\nchoice            B/building  encode ms  px differing (default / strokes)  volume IoU 60/30/10/3');
for (const r of rows) {
  console.log(`${r.name.padEnd(17)} ${r.bytes_per_building.toFixed(1).padStart(10)}  ${r.encode_ms.toFixed(0).padStart(9)}  ${STYLES.map((s) => `${(100 * r.pixels_differing[s]).toFixed(3)} %`).join(' / ').padStart(32)}  ${iouText(r.shadow_iou_volumes)}`);
}
const colors = { default: '#1f77b4', strokes: '#d62728' };
writeFileSync(path.join(path.dirname(out), 'bytes.svg'), scatter({
  title: 'Helsinki: bytes per building against pixels differing from the finest encoding',
  xLabel: 'bytes per building', yLabel: '% of pixels differing (OSMesa, 512²)', colors,
  points: rows.flatMap((r) => STYLES.map((s) => ({ x: r.bytes_per_building, y: 100 * r.pixels_differing[s], series: s, label: s === 'default' ? r.name : '' }))),
}));
writeFileSync(path.join(path.dirname(out), 'bytes_iou.svg'), scatter({
  title: 'Helsinki: bytes per building against shadow-volume IoU at 10°',
  xLabel: 'bytes per building', yLabel: 'IoU against ray-cast truth', colors: { 'IoU 10°': '#2ca02c' },
  points: rows.map((r) => ({ x: r.bytes_per_building, y: r.shadow_iou_volumes['10'], series: 'IoU 10°', label: r.name })),
}));
console.log(`wrote ${out}, bytes.svg, bytes_iou.svg`);
