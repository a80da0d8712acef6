// Façade level of detail in the real viewer (docs/rendering.md "Façades"): along a
// camera path that backs away from the street-level façade view with a hand-held wobble,
// the buildings showing windows change little from frame to frame — the flicker metric
// of scripts/bench/lod_metrics.mjs over per-building window masks, with a bound — and
// less than on the same path without the hysteresis band (the levels the viewer holds
// per drawable are the state; a viewer that lost them between frames would flicker as
// much as one without the band).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { startServer } from '../support/server.mjs';
import { launchBrowser, collectPageErrors } from '../support/browser.mjs';
import { helsinkiTileset, repoRoot } from '../support/paths.mjs';
import { FACADE_CAMERA } from './reference_view.mjs';
import { flicker } from '../../scripts/bench/lod_metrics.mjs';

// Measured 0.031 with the band (the buildings leaving windows as the camera backs away),
// 0.071 without it, on Helsinki at 480 × 360.
const FLICKER_BOUND = 0.04;
const FRAMES = 24;
const tilesetDir = helsinkiTileset();
const skip = !(tilesetDir && existsSync(path.join(tilesetDir, 'tileset.json'))) && `no Helsinki tileset at ${tilesetDir} (MERIAN_HELSINKI_TILESET)`;

// Backwards along the view, 4 m per frame, wobbling ±3 m along it at 1.07 rad per frame.
function pathCameras() {
  const h = (FACADE_CAMERA.heading * Math.PI) / 180;
  const mLat = 1 / 111320, mLon = 1 / (111320 * Math.cos((FACADE_CAMERA.lat * Math.PI) / 180));
  return Array.from({ length: FRAMES }, (_, i) => {
    const back = 4 * i + 3 * Math.sin(1.07 * i);
    return { ...FACADE_CAMERA, lon: FACADE_CAMERA.lon - back * Math.sin(h) * mLon, lat: FACADE_CAMERA.lat - back * Math.cos(h) * mLat };
  });
}

let server, context;
before(async () => {
  if (skip) return;
  server = await startServer({ tilesets: { helsinki: tilesetDir } });
  context = await launchBrowser({ viewport: { width: 520, height: 400 }, deviceScaleFactor: 1 });
});
after(async () => {
  if (context) await context.close();
  if (server) await server.stop();
});

// Window flicker per frame along the path with the style's hysteresis h.
async function along(h) {
  const page = await context.newPage();
  const errors = collectPageErrors(page);
  try {
    const q = new URLSearchParams({ tileset: 'helsinki', style: 'architectural', w: '480', h: '360',
      ...Object.fromEntries(Object.entries(FACADE_CAMERA).map(([k, v]) => [k, String(v)])) });
    await page.goto(`${server.url}/?${q}`);
    await page.waitForFunction(() => window.merianViewer && typeof window.merianViewer.whenIdle === 'function', null, { timeout: 60000 });
    await page.evaluate(() => window.merianViewer.whenIdle());
    const style = JSON.parse(readFileSync(path.join(repoRoot, 'config', 'styles', 'architectural.json'), 'utf8'));
    style.facades = { ...style.facades, hysteresis: h };
    await page.evaluate(async (s) => {
      const r = window.merianViewer.setStyle(s);
      if (!r.ok) throw new Error(r.error);
      await window.merianViewer.whenIdle();
    }, style);
    const frames = [];
    for (const cam of pathCameras()) {
      frames.push(await page.evaluate(async (c) => {
        window.merianViewer.setCamera(c);
        await window.merianViewer.whenIdle();
        return window.merianViewer.facadeLevelsByTile();
      }, cam));
    }
    assert.deepEqual(errors, [], 'no console errors');
    const flips = [];
    let windows = 0;
    for (let i = 1; i < frames.length; i++) {
      // the buildings of the tiles drawn in both frames, windows (level 2) or not
      const a = [], b = [];
      for (const [id, la] of Object.entries(frames[i - 1])) {
        const lb = frames[i][id];
        if (!lb) continue;
        for (let f = 0; f < la.length; f++) { a.push(la[f] === 2 ? 1 : 0); b.push(lb[f] === 2 ? 1 : 0); }
      }
      windows += b.reduce((s, x) => s + x, 0);
      flips.push(flicker(Uint8Array.from(a), Uint8Array.from(b)));
    }
    return { mean: flips.reduce((s, x) => s + x, 0) / flips.length, windows };
  } finally {
    await page.close();
  }
}

test('façade levels along a wobbling camera path: window flicker bounded, below the same path without hysteresis', { skip, timeout: 900000 }, async () => {
  const held = await along(0.2);
  const none = await along(0);
  console.log(`window flicker per frame: ${held.mean.toFixed(4)} with hysteresis 0.2, ${none.mean.toFixed(4)} without; ${held.windows} building-frames with windows`);
  assert.ok(held.windows > FRAMES, 'the path shows windows');
  assert.ok(held.mean <= FLICKER_BOUND, `window flicker ${held.mean.toFixed(4)} ≤ ${FLICKER_BOUND}`);
  assert.ok(held.mean < none.mean, `hysteresis lowers the flicker (${held.mean.toFixed(4)} < ${none.mean.toFixed(4)})`);
});
