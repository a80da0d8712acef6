// What the benchmarks share: the median they quote, the OSMesa render benchmark
// binary, the camera as its command-line arguments, and the atomic write of
// <build>/bench/NAME.json (a reader never sees half a result).
import { existsSync, mkdirSync, renameSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { buildDir } from '../../tests/support/paths.mjs';

// The middle value (the mean of the two middle ones for an even count); null for none.
export function median(xs) {
  const s = [...xs].sort((a, b) => a - b);
  if (!s.length) return null;
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
}

// merian-render-bench of the build (server/src/render), refused when not built.
export function renderBench(build = buildDir) {
  const bin = path.join(build, 'server', 'src', 'render', 'merian-render-bench');
  if (!existsSync(bin)) throw new Error(`not built: ${bin}`);
  return bin;
}

// A tileset directory the benchmark needs, refused when it has no tileset.json.
export function requireTileset(dir) {
  if (!existsSync(path.join(dir, 'tileset.json'))) throw new Error(`no tileset at ${dir}`);
  return dir;
}

// {lon, lat, height, heading, pitch, fov} as merian-render-bench's --lon … --fov.
export function cameraArgs(cam) {
  return ['lon', 'lat', 'height', 'heading', 'pitch', 'fov'].flatMap((k) => [`--${k}`, String(cam[k])]);
}

// Writes doc as <build>/bench/NAME.json through a temp file; returns the path.
export function writeBenchJson(name, doc, build = buildDir) {
  const dir = path.join(build, 'bench');
  mkdirSync(dir, { recursive: true });
  const file = path.join(dir, `${name}.json`);
  writeFileSync(`${file}.tmp`, `${JSON.stringify(doc, null, 2)}\n`);
  renameSync(`${file}.tmp`, file);
  return file;
}

// The viewer's ms per frame (measureFrames) for `params` (tileset, style, w, h and the camera
// of cameraArgs' shape): one warm-up frame, then the median of 3 runs of
// max(2, frames / 3) frames, in a fresh page of `context` (Chromium) on the server at `url`.
export async function viewerFrameMs(context, url, params, frames) {
  const page = await context.newPage();
  try {
    await page.goto(`${url}/?${new URLSearchParams(params)}`);
    await page.waitForFunction(() => window.merianViewer && typeof window.merianViewer.whenIdle === 'function', null, { timeout: 60000 });
    const runs = await page.evaluate(async (n) => {
      await window.merianViewer.whenIdle();
      window.merianViewer.measureFrames(1);  // warm-up
      return Array.from({ length: 3 }, () => window.merianViewer.measureFrames(n));
    }, Math.max(2, Math.round(frames / 3)));
    return median(runs);
  } finally {
    await page.close();
  }
}
