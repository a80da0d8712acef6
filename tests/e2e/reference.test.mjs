// Reference pictures: the WebGL2 viewer (headless Chromium, SwiftShader) and the
// OSMesa thumbnail endpoint draw the same camera over the served Helsinki tileset
// with the same shaders/ and passes.json; the pictures must agree
// (docs/rendering.md "Reference pictures": pixelmatch threshold 0.1, anti-aliased pixels counted, MSAA off,
// ≤ 1 % differing pixels) and must show the city (not blank).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import pixelmatch from 'pixelmatch';
import { startServer } from '../support/server.mjs';
import { launchBrowser, collectPageErrors } from '../support/browser.mjs';
import { buildDir, helsinkiTileset } from '../support/paths.mjs';
import { REFERENCE_VIEWS } from './reference_view.mjs';

const MAX_DIFF = 0.01;
const tilesetDir = helsinkiTileset();
const skip = !(tilesetDir && existsSync(path.join(tilesetDir, 'tileset.json'))) && `no Helsinki tileset at ${tilesetDir} (MERIAN_HELSINKI_TILESET)`;

const query = (view) => new URLSearchParams({
  tileset: 'helsinki', style: view.style, w: String(view.width), h: String(view.height), ...(view.time ? { time: view.time } : {}),
  ...Object.fromEntries(Object.entries(view.camera).map(([k, v]) => [k, String(v)])),
}).toString();

// Dark pixels are edge strokes: a picture of buildings has many, sky and ground none.
function darkFraction(png) {
  let dark = 0;
  for (let i = 0; i < png.data.length; i += 4) {
    if (png.data[i] + png.data[i + 1] + png.data[i + 2] < 3 * 90) dark++;
  }
  return dark / (png.width * png.height);
}

let server, context;
before(async () => {
  if (skip) return;
  server = await startServer({ tilesets: { helsinki: tilesetDir } });
  context = await launchBrowser({ viewport: { width: 800, height: 700 }, deviceScaleFactor: 1 });
});
after(async () => {
  if (context) await context.close();
  if (server) await server.stop();
});

for (const view of REFERENCE_VIEWS) {
  test(`viewer (WebGL2) and thumbnail (OSMesa) agree: ${view.name}`, { skip, timeout: 180000 }, async () => {
    const { width: W, height: H } = view;
    const res = await fetch(`${server.url}/thumbnail.png?${query(view)}`);
    assert.equal(res.status, 200, `thumbnail: HTTP ${res.status} ${await res.clone().text().catch(() => '')}`);
    const osmesa = PNG.sync.read(Buffer.from(await res.arrayBuffer()));
    assert.deepEqual([osmesa.width, osmesa.height], [W, H], 'thumbnail size');

    const page = await context.newPage();
    const errors = collectPageErrors(page);
    try {
      await page.goto(`${server.url}/?${query(view)}`);
      await page.waitForFunction(() => window.merianViewer && typeof window.merianViewer.whenIdle === 'function', null, { timeout: 60000 });
      await page.evaluate(() => window.merianViewer.whenIdle());
      // The canvas as drawn (the viewer keeps its drawing buffer), exactly W×H.
      const dataUrl = await page.evaluate(() => document.querySelector('canvas').toDataURL('image/png'));
      const webgl = PNG.sync.read(Buffer.from(dataUrl.split(',')[1], 'base64'));
      assert.deepEqual([webgl.width, webgl.height], [W, H], 'canvas size');

      // Picking through the real viewer: a grid over the picture hits buildings.
      const hits = await page.evaluate(() => {
        let n = 0;
        const rect = document.querySelector('canvas').getBoundingClientRect();
        for (let y = 0; y < 16; y++) for (let x = 0; x < 16; x++) {
          if (window.merianViewer.pick(((x + 0.5) * rect.width) / 16, ((y + 0.5) * rect.height) / 16)) n++;
        }
        return n;
      });

      // the façade levels the viewer holds per drawable (docs/rendering.md "Façades")
      const levels = await page.evaluate(() => window.merianViewer.facadeLevelCounts());

      const diff = new PNG({ width: W, height: H });
      const differing = pixelmatch(webgl.data, osmesa.data, diff.data, W, H, { threshold: 0.1, includeAA: true });
      const fraction = differing / (W * H);
      const outDir = path.join(buildDir, 'test-output', 'reference', view.name);
      mkdirSync(outDir, { recursive: true });
      writeFileSync(path.join(outDir, 'webgl.png'), PNG.sync.write(webgl));
      writeFileSync(path.join(outDir, 'osmesa.png'), PNG.sync.write(osmesa));
      writeFileSync(path.join(outDir, 'diff.png'), PNG.sync.write(diff));
      const summary = { ...view, differing, fraction, pickHits: hits, facadeLevels: levels, darkOsmesa: darkFraction(osmesa), darkWebgl: darkFraction(webgl) };
      writeFileSync(path.join(outDir, 'result.json'), `${JSON.stringify(summary, null, 2)}\n`);
      console.log(`reference ${view.name}: ${differing} of ${W * H} pixels differ (${(fraction * 100).toFixed(3)} %), ${hits}/256 picks hit buildings; pictures in ${outDir}`);

      assert.deepEqual(errors, [], 'no console errors in the viewer');
      assert.ok(summary.darkOsmesa > 0.02, `OSMesa picture nearly blank: ${(summary.darkOsmesa * 100).toFixed(2)} % edge pixels`);
      assert.ok(summary.darkWebgl > 0.02, `WebGL picture nearly blank: ${(summary.darkWebgl * 100).toFixed(2)} % edge pixels`);
      assert.ok(hits >= 40, `only ${hits} of 256 grid picks hit a building`);
      assert.ok(fraction <= MAX_DIFF, `${(fraction * 100).toFixed(3)} % pixels differ (max ${MAX_DIFF * 100} %)`);
      // a façade close-up draws its nearest buildings' windows, its farthest as plain walls
      if (view.name.startsWith('facades-')) assert.ok(levels[2] > 0 && levels[0] > 0, `façade levels (plain, bands, windows): ${levels}`);
    } finally {
      await page.close();
    }
  });
}
