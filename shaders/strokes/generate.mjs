// Generates the stroke texture atlas shaders/strokes/strokes.png (layout in
// shaders/strokes/README.md): pencil, ink, brush and chalk strokes, each with
// start, middle (tiles horizontally) and end segments. Deterministic: integer
// hashing and + - * / sqrt only (IEEE-exact), so every run writes the same bytes.
//   node shaders/strokes/generate.mjs [out.png]
import { writeFileSync, renameSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { PNG } from 'pngjs';

export const SEG = { start: 64, middle: 128, end: 64 };   // texels along
export const ROW = 32;                                      // texels across, per type
export const TYPES = ['pencil', 'ink', 'brush', 'chalk'];
const W = SEG.start + SEG.middle + SEG.end;
const PERIOD = SEG.middle;

function hash(x, y, s) {
  let h = (Math.imul(x, 374761393) + Math.imul(y, 668265263) + Math.imul(s, 2147483647)) | 0;
  h = Math.imul(h ^ (h >>> 13), 1274126177);
  return ((h ^ (h >>> 16)) >>> 0) / 4294967296;
}
const smooth = (t) => t * t * (3 - 2 * t);
const clamp01 = (t) => (t < 0 ? 0 : t > 1 ? 1 : t);
// Value noise periodic in u with period PERIOD/cell cells (so the middle tiles).
function noise(u, v, cell, seed) {
  const cu = u / cell, cv = v / cell;
  const iu = Math.floor(cu), iv = Math.floor(cv);
  const fu = smooth(cu - iu), fv = smooth(cv - iv);
  const n = PERIOD / cell;
  const wrap = (i) => ((i % n) + n) % n;
  const a = hash(wrap(iu), iv, seed), b = hash(wrap(iu + 1), iv, seed);
  const c = hash(wrap(iu), iv + 1, seed), d = hash(wrap(iu + 1), iv + 1, seed);
  return (a + (b - a) * fu) + ((c + (d - c) * fu) - (a + (b - a) * fu)) * fv;
}

// u: along in texels, -SEG.start..0 start, 0..middle middle, middle..+end end;
// v: across, -1..1. Returns [intensity, alpha] in 0..1.
function stroke(type, u, v) {
  // taper over the start/end segments (0 at the outer tip, 1 inside the middle)
  const t0 = clamp01((u + SEG.start) / SEG.start), t1 = clamp01((SEG.middle + SEG.end - u) / SEG.end);
  const taper = smooth(Math.min(t0, t1));
  const av = v < 0 ? -v : v;
  switch (type) {
    case 'pencil': {
      const half = 0.55 * (0.35 + 0.65 * taper);
      const edge = clamp01((half - av) / 0.12);
      const grain = noise(u, v * 16, 2, 1) * 0.6 + noise(u, v * 16, 8, 2) * 0.4;
      return [0.75 + 0.25 * grain, edge * clamp01(0.35 + 0.75 * grain) * (0.6 + 0.4 * taper)];
    }
    case 'ink': {
      const wob = noise(u, 0, 32, 3) - 0.5;
      const half = 0.7 * (0.25 + 0.75 * taper) + 0.08 * wob;
      return [0.05, clamp01((half - av) / 0.08)];
    }
    case 'brush': {
      const half = 0.9 * (0.15 + 0.85 * taper);
      const edge = clamp01((half - av) / 0.2);
      // bristle streaks: noise stretched along u; dry towards the tail
      const streak = noise(u, v * 160, 16, 4);
      const dry = clamp01(streak * 1.6 - 0.25 - 0.5 * (1 - taper));
      return [0.25 + 0.2 * streak, edge * (0.3 + 0.7 * dry)];
    }
    default: { // chalk
      const rough = noise(u, v * 8, 4, 5) - 0.5;
      const half = 0.8 * (0.3 + 0.7 * taper) + 0.15 * rough;
      const edge = clamp01((half - av) / 0.1);
      const grit = noise(u, v * 32, 1, 6);
      return [0.95, edge * (grit > 0.35 ? 0.55 + 0.45 * grit : 0.1)];
    }
  }
}

export function generateAtlas() {
  const png = new PNG({ width: W, height: ROW * TYPES.length });
  TYPES.forEach((type, row) => {
    for (let y = 0; y < ROW; y++) {
      const v = ((y + 0.5) / ROW) * 2 - 1;
      for (let x = 0; x < W; x++) {
        const [i, a] = stroke(type, x + 0.5 - SEG.start, v);
        const o = ((row * ROW + y) * W + x) * 4;
        const g = Math.round(clamp01(i) * 255);
        png.data[o] = g; png.data[o + 1] = g; png.data[o + 2] = g;
        png.data[o + 3] = Math.round(clamp01(a) * 255);
      }
    }
  });
  return PNG.sync.write(png, { colorType: 6 });
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const out = process.argv[2] || path.join(path.dirname(fileURLToPath(import.meta.url)), 'strokes.png');
  const tmp = `${out}.tmp`;
  writeFileSync(tmp, generateAtlas());
  renameSync(tmp, out);
  console.log(`wrote ${out}`);
}
