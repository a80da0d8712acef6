// Reference pictures: the WebGL2 viewer (headless Chromium, SwiftShader) and the
// OSMesa thumbnail endpoint draw the same camera over the served Helsinki tileset
// with the same shaders/ and passes.json; the pictures must agree
// (DESIGN.md: pixelmatch threshold 0.1, anti-aliased pixels counted, MSAA off,
// ≤ 1 % differing pixels) and must show the city (not blank).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import pixelmatch from 'pixelmatch';
import { startServer } from '../support/server.mjs';
import { launchBrowser, collectPageErrors } from '../support/browser.mjs';
import { buildDir, helsinkiTileset } from '../support/paths.mjs';
import { REFERENCE_CAMERA, REFERENCE_SIZE } from './reference_view.mjs';

const { width: W, height: H } = REFERENCE_SIZE;
const MAX_DIFF = 0.01;

const tilesetDir = helsinkiTileset();
const haveTileset = tilesetDir && existsSync(path.join(tilesetDir, 'tileset.json'));
const query = (extra) => new URLSearchParams({
  tileset: 'helsinki', style: 'default', w: String(W), h: String(H),
  ...Object.fromEntries(Object.entries(REFERENCE_CAMERA).map(([k, v]) => [k, String(v)])), ...extra,
}).toString();

// Dark pixels are edge strokes: a picture of buildings has many, sky and ground none.
function darkFraction(png) {
  let dark = 0;
  for (let i = 0; i < png.data.length; i += 4) {
    if (png.data[i] + png.data[i + 1] + png.data[i + 2] < 3 * 90) dark++;
  }
  return dark / (png.width * png.height);
}

test('viewer (WebGL2) and thumbnail (OSMesa) draw the same picture', { skip: !haveTileset && `no Helsinki tileset at ${tilesetDir} (MERIAN_HELSINKI_TILESET)`, timeout: 240000 }, async () => {
  const server = await startServer({ tilesets: { helsinki: tilesetDir } });
  let context;
  try {
    const res = await fetch(`${server.url}/thumbnail.png?${query({})}`);
    assert.equal(res.status, 200, `thumbnail: HTTP ${res.status} ${await res.clone().text().catch(() => '')}`);
    const osmesa = PNG.sync.read(Buffer.from(await res.arrayBuffer()));
    assert.equal(osmesa.width, W);
    assert.equal(osmesa.height, H);

    context = await launchBrowser({ viewport: { width: W + 200, height: H + 200 }, deviceScaleFactor: 1 });
    const page = await context.newPage();
    const errors = collectPageErrors(page);
    await page.goto(`${server.url}/?${query({})}`);
    await page.waitForFunction(() => window.merianViewer && typeof window.merianViewer.whenIdle === 'function', null, { timeout: 60000 });
    await page.evaluate(() => window.merianViewer.whenIdle());
    // The canvas as drawn (the viewer keeps its drawing buffer), exactly W×H.
    const dataUrl = await page.evaluate(() => document.querySelector('canvas').toDataURL('image/png'));
    const webgl = PNG.sync.read(Buffer.from(dataUrl.split(',')[1], 'base64'));
    assert.equal(webgl.width, W, 'canvas width');
    assert.equal(webgl.height, H, 'canvas height');

    // Picking through the real viewer: a grid over the picture hits buildings.
    const hits = await page.evaluate(({ w, h }) => {
      let n = 0;
      const rect = document.querySelector('canvas').getBoundingClientRect();
      for (let y = 0; y < 16; y++) for (let x = 0; x < 16; x++) {
        if (window.merianViewer.pick(((x + 0.5) * rect.width) / 16, ((y + 0.5) * rect.height) / 16)) n++;
      }
      return n;
    }, { w: W, h: H });

    const diff = new PNG({ width: W, height: H });
    const differing = pixelmatch(webgl.data, osmesa.data, diff.data, W, H, { threshold: 0.1, includeAA: true });
    const fraction = differing / (W * H);
    const outDir = path.join(buildDir, 'test-output', 'reference');
    mkdirSync(outDir, { recursive: true });
    writeFileSync(path.join(outDir, 'webgl.png'), PNG.sync.write(webgl));
    writeFileSync(path.join(outDir, 'osmesa.png'), PNG.sync.write(osmesa));
    writeFileSync(path.join(outDir, 'diff.png'), PNG.sync.write(diff));
    writeFileSync(path.join(outDir, 'result.json'), JSON.stringify({ camera: REFERENCE_CAMERA, width: W, height: H, differing, fraction, pickHits: hits, darkOsmesa: darkFraction(osmesa), darkWebgl: darkFraction(webgl) }, null, 2));
    console.log(`reference: ${differing} of ${W * H} pixels differ (${(fraction * 100).toFixed(3)} %), ${hits}/256 picks hit buildings; pictures in ${outDir}`);

    assert.deepEqual(errors, [], 'no console errors in the viewer');
    assert.ok(darkFraction(osmesa) > 0.02, `OSMesa picture nearly blank: ${(darkFraction(osmesa) * 100).toFixed(2)} % edge pixels`);
    assert.ok(darkFraction(webgl) > 0.02, `WebGL picture nearly blank: ${(darkFraction(webgl) * 100).toFixed(2)} % edge pixels`);
    assert.ok(hits >= 40, `only ${hits} of 256 grid picks hit a building`);
    assert.ok(fraction <= MAX_DIFF, `${(fraction * 100).toFixed(3)} % pixels differ (max ${MAX_DIFF * 100} %)`);
  } finally {
    if (context) await context.close();
    await server.stop();
  }
});
