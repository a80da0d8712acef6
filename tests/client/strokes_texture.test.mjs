// The committed stroke atlas (shaders/strokes/strokes.png) is what the generator
// makes now (deterministic), has the documented layout, and every stroke type has
// visible start, middle and end segments whose middle tiles seamlessly.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import { generateAtlas, SEG, ROW, TYPES } from '../../shaders/strokes/generate.mjs';
import { repoRoot } from '../support/paths.mjs';

const committed = readFileSync(path.join(repoRoot, 'shaders', 'strokes', 'strokes.png'));

test('committed atlas equals a fresh run of the generator', () => {
  const a = generateAtlas(), b = generateAtlas();
  assert.ok(a.equals(b), 'two runs differ');
  assert.ok(a.equals(committed), 'shaders/strokes/strokes.png is stale: run node shaders/strokes/generate.mjs');
});

test('layout: one row per type, start | middle | end, coverage in every segment', () => {
  const png = PNG.sync.read(committed);
  const W = SEG.start + SEG.middle + SEG.end;
  assert.deepEqual([png.width, png.height], [W, ROW * TYPES.length]);
  const alpha = (x, y) => png.data[(y * W + x) * 4 + 3];
  TYPES.forEach((type, row) => {
    const cover = (x0, x1) => {
      let s = 0;
      for (let y = row * ROW; y < (row + 1) * ROW; y++) for (let x = x0; x < x1; x++) s += alpha(x, y);
      return s / ((x1 - x0) * ROW * 255);
    };
    const start = cover(0, SEG.start), mid = cover(SEG.start, SEG.start + SEG.middle), end = cover(W - SEG.end, W);
    assert.ok(mid > 0.15, `${type}: middle coverage ${mid}`);
    // start and end taper: less ink than the middle, but some
    assert.ok(start > 0.03 && start < mid, `${type}: start ${start} vs middle ${mid}`);
    assert.ok(end > 0.03 && end < mid, `${type}: end ${end} vs middle ${mid}`);
    // the tips are (nearly) empty
    assert.ok(cover(0, 2) < 0.35 * mid && cover(W - 2, W) < 0.35 * mid, `${type}: blunt tips`);
    // seamless tiling: last middle column vs first middle column differ little
    let d = 0;
    for (let y = row * ROW; y < (row + 1) * ROW; y++) d += Math.abs(alpha(SEG.start, y) - alpha(SEG.start + SEG.middle - 1, y));
    assert.ok(d / ROW < 40, `${type}: middle does not tile (mean |Δα| ${d / ROW})`);
  });
});
