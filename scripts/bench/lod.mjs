// Level-of-abstraction benchmark (docs/rendering.md "Tile selection"): renders a
// tileset with the OSMesa renderer (merian-render-bench for selections and timed
// frames, one merian-server's /thumbnail.png for the rest) along a top-down zoom-out
// path from 300 m to the whole city, once per abstraction setting (max SSE) and once
// at full detail (max SSE 1e-9: every leaf in view), and measures per view
//   - tiles drawn and bytes loaded (the selection's .glb sizes),
//   - frame time (median of --frames warm frames),
//   - building pixels (mask style) against the full-detail render, pixels whose
//     building/ground class differs from it, and pixels differing from it in the
//     default style (pixelmatch 0.1),
//   - at the overview: building pixels against the share of the view the input
//     footprints cover (rasterized from the leaf tiles' ground faces);
// and the edge flicker along a slow path (share of edge pixels flipping between
// consecutive frames). Writes build/bench/lod.json and lod.svg; prints the goals.
//   node scripts/bench/lod.mjs --tileset DIR [--sse 4,8,16,32,64] [--steps 8]
//        [--flicker-steps 40] [--size 512x512] [--frames 3] [--out build/bench/lod.json]
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseTilesetJson } from '../../client/src/core/tileset_json.js';
import { cameraFromGeodetic } from '../../client/src/core/camera.js';
import { ecefToGeodeticDeg } from '../../client/src/core/geodesy.js';
import { transformPoint } from '../../client/src/core/mat4.js';
import { PNG } from 'pngjs';
import { scatter } from './svg_chart.mjs';
import { cameraArgs, renderBench } from './support.mjs';
import { startServer } from '../../tests/support/server.mjs';
import {
  maskStyle, edgeStyle, readPng, buildingMask, edgeMask, share, flicker, differing, footprintTriangles, footprintShare,
} from './lod_metrics.mjs';

// Full detail: a max SSE this small refines every tile with an error down to the
// leaves (styles refuse 0).
export const FULL_DETAIL = 1e-9;

const repo = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const build = process.env.MERIAN_BUILD_DIR || path.join(repo, 'build');

function parseArgs(argv) {
  const o = { sse: [4, 8, 16, 32, 64], steps: 8, flickerSteps: 40, size: [512, 512], frames: 3, out: path.join(build, 'bench', 'lod.json'), near: 300 };
  for (let i = 0; i < argv.length; i += 2) {
    const [k, v] = [argv[i], argv[i + 1]];
    if (v === undefined) throw new Error(`${k}: value missing`);
    if (k === '--tileset') o.tileset = path.resolve(v);
    else if (k === '--sse') o.sse = v.split(',').map(Number);
    else if (k === '--steps') o.steps = Number(v);
    else if (k === '--flicker-steps') o.flickerSteps = Number(v);
    else if (k === '--size') o.size = v.split('x').map(Number);
    else if (k === '--frames') o.frames = Number(v);
    else if (k === '--near') o.near = Number(v);
    else if (k === '--out') o.out = path.resolve(v);
    else throw new Error(`unknown option ${k}`);
  }
  if (!o.tileset) throw new Error('--tileset DIR is required');
  if (o.sse.some((s) => !(s > 0)) || !(o.steps >= 2) || !(o.flickerSteps >= 2)) throw new Error('--sse values > 0, --steps and --flicker-steps ≥ 2');
  return o;
}

// The city's centre and the height at which a top-down camera sees the whole root box.
export function cityView(json, tilesetUrl, fov = 45) {
  const tree = parseTilesetJson(json, tilesetUrl);
  if (!tree.ok) throw new Error(tree.error);
  const { root, rootTransform } = tree.value;
  const c = root.box.center;
  const half = [0, 1].map((i) => root.box.axes.reduce((s, a) => s + Math.abs(a[i]), 0));
  const geo = ecefToGeodeticDeg(transformPoint(rootTransform, [c[0], c[1], 0]));
  const top = root.box.axes.reduce((s, a) => s + Math.abs(a[2]), c[2]);
  // half extent / tan(fov/2) above the tallest building, and 2 % margin
  const height = (1.02 * Math.max(...half)) / Math.tan((fov * Math.PI) / 360) + top;
  return { lon: geo.lon, lat: geo.lat, height, fov, tree: tree.value };
}

// A top-down zoom-out path of n heights, geometric from `near` to `far`.
export const zoomPath = (near, far, n) => Array.from({ length: n }, (_, i) => near * (far / near) ** (i / (n - 1)));

// Selections and timed frames from merian-render-bench (a process per call: cold
// tile loading, then `frames` warm frames); untimed pictures from one merian-server
// (/thumbnail.png, whose caches keep the decoded tiles) with the bench's styles in a
// styles directory of its own. Styles are named by kind and max SSE.
export async function renderer(tilesetDir, tmp, [w, h], styles, sseValues) {
  const bench = renderBench(build);
  const stylesDir = path.join(tmp, 'styles');
  mkdirSync(stylesDir, { recursive: true });
  const names = new Map();
  const styleName = (kind, maxSse) => {
    const key = `${kind}-${maxSse === FULL_DETAIL ? 'full' : maxSse}`;
    if (!names.has(key)) {
      writeFileSync(path.join(stylesDir, `${key}.json`), JSON.stringify({ ...styles[kind], name: key, max_sse: maxSse }));
      names.set(key, path.join(stylesDir, `${key}.json`));
    }
    return key;
  };
  // the server reads its styles once, at start
  for (const kind of Object.keys(styles)) for (const v of [...sseValues, FULL_DETAIL]) styleName(kind, v);
  const server = await startServer({ tilesets: { city: tilesetDir }, args: ['--styles-dir', stylesDir, '--thumbnail-max-size', String(Math.max(w, h, 2048))] });
  const cam = (v) => ({ lon: v.lon, lat: v.lat, height: v.height, heading: 0, pitch: -90, fov: v.fov });
  const camArgs = (v) => cameraArgs(cam(v));
  let n = 0;
  return {
    select(view, maxSse) {
      const args = ['--tileset', tilesetDir, '--select', '--size', `${w}x${h}`, '--style', names.get(styleName('picture', maxSse)), ...camArgs(view)];
      return JSON.parse(execFileSync(bench, args, { encoding: 'utf8' })).selected;
    },
    timed(view, maxSse, frames) {
      const png = path.join(tmp, `r${n++}.png`);
      const args = ['--tileset', tilesetDir, '--size', `${w}x${h}`, '--style', names.get(styleName('picture', maxSse)), '--frames', String(frames), '--png', png, ...camArgs(view)];
      const out = JSON.parse(execFileSync(bench, args, { encoding: 'utf8', maxBuffer: 1 << 24 }));
      const image = readPng(png);
      rmSync(png);
      return { image, ms: out.results[0].median_ms_rgba };
    },
    async picture(view, kind, maxSse) {
      const q = new URLSearchParams({ tileset: 'city', style: styleName(kind, maxSse), w: String(w), h: String(h), ...Object.fromEntries(Object.entries(cam(view)).map(([k, x]) => [k, String(x)])) });
      let res;
      for (let attempt = 0; !res; attempt++) {
        try {
          res = await fetch(`${server.url}/thumbnail.png?${q}`);
        } catch (err) {
          // a dropped keep-alive connection: one retry on a new one
          if (attempt > 0) throw new Error(`thumbnail ${q}: ${err.message}${err.cause ? ` (${err.cause.message ?? err.cause})` : ''}`);
        }
      }
      if (!res.ok) throw new Error(`thumbnail ${q}: HTTP ${res.status} ${await res.text()}`);
      return PNG.sync.read(Buffer.from(await res.arrayBuffer()));
    },
    stop: () => server.stop(),
  };
}

export function tileBytes(tilesetDir, uris) {
  return uris.reduce((s, u) => s + statSync(path.join(tilesetDir, u)).size, 0);
}

function allTileBytes(dir) {
  let sum = 0;
  for (const e of readdirSync(dir, { withFileTypes: true })) {
    const p = path.join(dir, e.name);
    if (e.isDirectory()) sum += allTileBytes(p);
    else if (e.name.endsWith('.glb')) sum += statSync(p).size;
  }
  return sum;
}

async function main() {
  const o = parseArgs(process.argv.slice(2));
  const tilesetJson = path.join(o.tileset, 'tileset.json');
  const json = JSON.parse(readFileSync(tilesetJson, 'utf8'));
  const city = cityView(json, 'file://' + tilesetJson);
  const base = JSON.parse(readFileSync(path.join(repo, 'config', 'styles', 'default.json'), 'utf8'));
  const styles = { picture: base, mask: maskStyle(base), edges: edgeStyle(base) };
  const tmp = mkdtempSync(path.join(tmpdir(), 'merian-lod-'));
  const defaultSse = base.max_sse ?? 16;
  const r = await renderer(o.tileset, tmp, o.size, styles, [...o.sse, defaultSse]);
  const totalBytes = allTileBytes(o.tileset);
  const heights = zoomPath(o.near, city.height, o.steps);
  const views = heights.map((height) => ({ lon: city.lon, lat: city.lat, height, fov: city.fov }));
  const log = (...a) => console.error('lod:', ...a);

  const full = [];
  for (const v of views) {
    const sel = r.select(v, FULL_DETAIL);
    const pic = r.timed(v, FULL_DETAIL, o.frames);
    const maskBits = buildingMask(await r.picture(v, 'mask', FULL_DETAIL));
    const mask = share(maskBits);
    log(`full detail at ${v.height.toFixed(0)} m: ${sel.length} tiles, ${pic.ms.toFixed(1)} ms, building share ${mask.toFixed(4)}`);
    full.push({ height: v.height, tiles: sel.length, bytes: tileBytes(o.tileset, sel), ms: pic.ms, building_share: mask, image: pic.image, mask: maskBits });
  }

  const settings = [];
  for (const maxSse of o.sse) {
    const points = [];
    for (const [i, v] of views.entries()) {
      const sel = r.select(v, maxSse);
      const pic = r.timed(v, maxSse, o.frames);
      const maskBits = buildingMask(await r.picture(v, 'mask', maxSse));
      const mask = share(maskBits);
      const p = {
        height: v.height, tiles: sel.length, bytes: tileBytes(o.tileset, sel), ms: pic.ms, building_share: mask,
        coverage_vs_full: full[i].building_share > 0 ? mask / full[i].building_share : null,
        differing_vs_full: differing(pic.image, full[i].image),
        mask_differing_vs_full: maskBits.reduce((a, b, k) => a + (b !== full[i].mask[k] ? 1 : 0), 0) / maskBits.length,
      };
      log(`max_sse ${maxSse} at ${v.height.toFixed(0)} m: ${p.tiles} tiles, ${(p.bytes / 1e6).toFixed(2)} MB, ${p.ms.toFixed(1)} ms, coverage ${p.coverage_vs_full?.toFixed(3)}, differing ${(100 * p.differing_vs_full).toFixed(2)} % (building pixels ${(100 * p.mask_differing_vs_full).toFixed(2)} %)`);
      points.push(p);
    }
    const mean = (k) => points.reduce((s, p) => s + (p[k] ?? 0), 0) / points.length;
    settings.push({
      max_sse: maxSse, points,
      mean_differing_vs_full: mean('differing_vs_full'), mean_mask_differing_vs_full: mean('mask_differing_vs_full'), mean_coverage_vs_full: mean('coverage_vs_full'),
      mean_ms: mean('ms'), total_bytes: points.reduce((s, p) => s + p.bytes, 0), max_tiles: Math.max(...points.map((p) => p.tiles)),
    });
  }

  // The overview's footprint share, from the input footprints.
  const overview = views[views.length - 1];
  const cam = cameraFromGeodetic({ ...overview, heading: 0, pitch: -90 }, city.tree.rootTransform, o.size[0], o.size[1]);
  const footprints = await footprintTriangles(o.tileset);
  const footprint_share = footprintShare(footprints, cam.clip, o.size[0], o.size[1]);

  // Edge flicker along a slow path, at the default setting and at full detail.
  const slow = zoomPath(o.near, city.height, o.flickerSteps).map((height) => ({ lon: city.lon, lat: city.lat, height, fov: city.fov }));
  const flickerAlong = async (maxSse) => {
    let prev = null;
    const f = [];
    for (const v of slow) {
      const m = edgeMask(await r.picture(v, 'edges', maxSse));
      if (prev) f.push(flicker(prev, m));
      prev = m;
    }
    return { mean: f.reduce((a, b) => a + b, 0) / f.length, max: Math.max(...f), per_step: f };
  };
  const flick = { max_sse: defaultSse, lod: await flickerAlong(defaultSse), full_detail: await flickerAlong(FULL_DETAIL) };
  flick.excess_mean = flick.lod.mean - flick.full_detail.mean;
  await r.stop();
  rmSync(tmp, { recursive: true, force: true });

  const def = settings.find((s) => s.max_sse === defaultSse) ?? settings[0];
  const ov = def.points[def.points.length - 1], close = def.points[0];
  const goals = {
    overview_building_share: ov.building_share,
    footprint_share,
    coverage_ratio: footprint_share > 0 ? ov.building_share / footprint_share : null,
    coverage_ok: ov.building_share >= 0.9 * footprint_share,
    overview_ms: ov.ms, close_ms: close.ms, frame_ratio: ov.ms / close.ms, frame_ok: ov.ms <= 1.5 * close.ms,
    overview_bytes: ov.bytes, total_bytes: totalBytes, bytes_share: ov.bytes / totalBytes, bytes_ok: ov.bytes <= 0.1 * totalBytes,
    max_tiles_drawn: def.max_tiles, tiles_ok: def.max_tiles <= 100,
  };
  const result = {
    tileset: o.tileset, size: o.size, frames: o.frames, path_heights_m: heights, default_max_sse: def.max_sse, goals,
    full_detail: full.map(({ image, mask, ...p }) => p), settings, flicker: flick,
  };
  mkdirSync(path.dirname(o.out), { recursive: true });
  writeFileSync(o.out, JSON.stringify(result, null, 2) + '\n');
  const svg = o.out.replace(/\.json$/, '') + '.svg';
  writeFileSync(svg, chart(result));
  console.log(`lod bench on ${o.tileset} (${o.size.join('x')}, ${o.steps} views ${o.near}-${city.height.toFixed(0)} m)`);
  console.log('max_sse  mean differing (building px)  mean coverage  MB loaded  mean ms  max tiles');
  for (const s of settings) {
    console.log(`${String(s.max_sse).padStart(7)}  ${(100 * s.mean_differing_vs_full).toFixed(2).padStart(12)} % (${(100 * s.mean_mask_differing_vs_full).toFixed(2).padStart(6)} %)  ${s.mean_coverage_vs_full.toFixed(3).padStart(13)}  ${(s.total_bytes / 1e6).toFixed(2).padStart(9)}  ${s.mean_ms.toFixed(1).padStart(7)}  ${String(s.max_tiles).padStart(9)}`);
  }
  const g = goals;
  console.log(`overview: building share ${g.overview_building_share.toFixed(4)} vs footprints ${g.footprint_share.toFixed(4)} (ratio ${g.coverage_ratio?.toFixed(3)}, goal ≥ 0.9): ${g.coverage_ok ? 'ok' : 'MISSED'}`);
  console.log(`overview frame ${g.overview_ms.toFixed(1)} ms vs close-up ${g.close_ms.toFixed(1)} ms (×${g.frame_ratio.toFixed(2)}, goal ≤ 1.5): ${g.frame_ok ? 'ok' : 'MISSED'}`);
  console.log(`overview bytes ${(g.overview_bytes / 1e6).toFixed(2)} MB of ${(g.total_bytes / 1e6).toFixed(2)} MB (${(100 * g.bytes_share).toFixed(1)} %, goal ≤ 10 %): ${g.bytes_ok ? 'ok' : 'MISSED'}`);
  console.log(`tiles drawn at most ${g.max_tiles_drawn} at max_sse ${def.max_sse} (goal ≤ 100): ${g.tiles_ok ? 'ok' : 'MISSED'}`);
  // The camera's own motion flips edge pixels too: what levels add is the excess over full detail.
  console.log(`edge flicker (max_sse ${flick.max_sse}): mean ${(100 * flick.lod.mean).toFixed(2)} %, max ${(100 * flick.lod.max).toFixed(2)} %; full detail mean ${(100 * flick.full_detail.mean).toFixed(2)} %; excess ${(100 * (flick.lod.mean - flick.full_detail.mean)).toFixed(2)} points`);
  console.log(`wrote ${o.out} and ${svg}`);
}

// Two panels side by side: fidelity (mean share of pixels whose building/ground
// class differs from full detail, and of pixels differing in the default style)
// against MB loaded and against mean frame time, one point per max SSE setting.
function chart(result) {
  const pts = (x) => result.settings.flatMap((s) => [
    { x: x(s), y: 100 * s.mean_mask_differing_vs_full, series: 'building pixels', label: `${s.max_sse} px` },
    { x: x(s), y: 100 * s.mean_differing_vs_full, series: 'picture' },
  ]);
  const colors = { 'building pixels': '#06c', picture: '#c60' };
  const a = scatter({ title: 'Fidelity vs bytes loaded (zoom-out path)', xLabel: 'MB loaded over the path', yLabel: '% pixels differing from full detail', points: pts((s) => s.total_bytes / 1e6), colors });
  const b = scatter({ title: 'Fidelity vs frame time (zoom-out path)', xLabel: 'mean frame ms (OSMesa)', yLabel: '% pixels differing from full detail', points: pts((s) => s.mean_ms), colors });
  const inner = (svg) => svg.replace(/^<svg[^>]*>/, '').replace(/<\/svg>\s*$/, '');
  return `<svg xmlns="http://www.w3.org/2000/svg" width="1280" height="420" font-family="sans-serif" font-size="11">\n<g>${inner(a)}</g>\n<g transform="translate(640 0)">${inner(b)}</g>\n</svg>\n`;
}

if (import.meta.url === `file://${process.argv[1]}`) {
  main().catch((err) => {
    console.error(`lod: ${err.message}`);
    process.exit(1);
  });
}
