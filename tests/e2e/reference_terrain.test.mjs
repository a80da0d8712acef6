// Reference pictures on terrain: Monaco (data/osm/monaco.osm.gz) tiled with its SRTM3
// crop (read in place from ../shared/data, skipped when absent), drawn by the WebGL2
// viewer (headless Chromium, SwiftShader) and the OSMesa thumbnail endpoint from the
// same camera; the pictures must agree as tests/e2e/reference.test.mjs requires
// (docs/rendering.md "Reference pictures": ≤ 1 % differing pixels), and the ground
// features must be seen on the relief: picks over the picture hit streets, squares
// and green draped on the terrain (docs/tile-format.md "Ground features"), not the
// terrain that covered them while they lay flat at z = 0.05.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, rmSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import pixelmatch from 'pixelmatch';
import { startServer } from '../support/server.mjs';
import { launchBrowser, collectPageErrors } from '../support/browser.mjs';
import { buildDir, repoRoot, tilerBin } from '../support/paths.mjs';

const MAX_DIFF = 0.01;
const shared = process.env.MERIAN_SHARED_DATA || path.resolve(repoRoot, '..', 'shared', 'data');
const dem = [path.join(shared, 'dem', 'monaco_srtm3.tif'), '/work/shared/data/dem/monaco_srtm3.tif'].find(existsSync);
const osm = path.join(repoRoot, 'data', 'osm', 'monaco.osm.gz');
const skip = (!dem && `no Monaco DEM (dem/monaco_srtm3.tif under ${shared}): terrain reference views skipped`) ||
  (!existsSync(tilerBin) && `no tiler at ${tilerBin}`);
const dir = path.join(buildDir, 'test-data', 'monaco-terrain');

// The README's Monaco view (far: the ground tiles are not selected yet, docs/tile-format.md
// "Ground features" tileset.json), and one closer over the harbour's streets, steeper,
// where at least `ground` of the picks must hit a ground feature.
const VIEWS = [
  { name: 'monaco-default', style: 'default', camera: { lon: 7.4235, lat: 43.7265, height: 420, heading: 340, pitch: -22, fov: 50 }, width: 480, height: 360, ground: 0 },
  { name: 'monaco-shadows-streets', style: 'shadows', camera: { lon: 7.4205, lat: 43.7285, height: 260, heading: 20, pitch: -40, fov: 50 }, width: 480, height: 360, ground: 40 },
];

const query = (view) => new URLSearchParams({
  tileset: 'monaco', style: view.style, w: String(view.width), h: String(view.height),
  ...Object.fromEntries(Object.entries(view.camera).map(([k, v]) => [k, String(v)])),
}).toString();

let server, context;
before(async () => {
  if (skip) return;
  rmSync(dir, { recursive: true, force: true });
  execFileSync(tilerBin, [osm, '--dem', dem, '-o', dir, '--progress', 'none'], { stdio: ['ignore', 'ignore', 'inherit'] });
  server = await startServer({ tilesets: { monaco: dir } });
  context = await launchBrowser({ viewport: { width: 800, height: 700 }, deviceScaleFactor: 1 });
});
after(async () => {
  if (context) await context.close();
  if (server) await server.stop();
});

for (const view of VIEWS) {
  test(`terrain: viewer (WebGL2) and thumbnail (OSMesa) agree, ground features on the relief: ${view.name}`, { skip, timeout: 240000 }, async () => {
    const { width: W, height: H } = view;
    const res = await fetch(`${server.url}/thumbnail.png?${query(view)}`);
    assert.equal(res.status, 200, `thumbnail: HTTP ${res.status} ${await res.clone().text().catch(() => '')}`);
    const osmesa = PNG.sync.read(Buffer.from(await res.arrayBuffer()));

    const page = await context.newPage();
    const errors = collectPageErrors(page);
    try {
      await page.goto(`${server.url}/?${query(view)}`);
      await page.waitForFunction(() => window.merianViewer && typeof window.merianViewer.whenIdle === 'function', null, { timeout: 60000 });
      await page.evaluate(() => window.merianViewer.whenIdle());
      const dataUrl = await page.evaluate(() => document.querySelector('canvas').toDataURL('image/png'));
      const webgl = PNG.sync.read(Buffer.from(dataUrl.split(',')[1], 'base64'));
      assert.deepEqual([webgl.width, webgl.height], [W, H], 'canvas size');

      // what a grid of picks over the picture hits: buildings, ground features, the terrain
      const hits = await page.evaluate(() => {
        const n = { ground: 0, terrain: 0, building: 0 };
        const rect = document.querySelector('canvas').getBoundingClientRect();
        for (let y = 0; y < 24; y++) for (let x = 0; x < 24; x++) {
          const p = window.merianViewer.pick(((x + 0.5) * rect.width) / 24, ((y + 0.5) * rect.height) / 24);
          if (!p) continue;
          const b = String(p.properties.building ?? '');
          if (b.startsWith('ground:')) n.ground++;
          else if (b === 'terrain') n.terrain++;
          else n.building++;
        }
        return n;
      });

      const diff = new PNG({ width: W, height: H });
      const differing = pixelmatch(webgl.data, osmesa.data, diff.data, W, H, { threshold: 0.1, includeAA: true });
      const fraction = differing / (W * H);
      const outDir = path.join(buildDir, 'test-output', 'reference', view.name);
      mkdirSync(outDir, { recursive: true });
      writeFileSync(path.join(outDir, 'webgl.png'), PNG.sync.write(webgl));
      writeFileSync(path.join(outDir, 'osmesa.png'), PNG.sync.write(osmesa));
      writeFileSync(path.join(outDir, 'diff.png'), PNG.sync.write(diff));
      writeFileSync(path.join(outDir, 'result.json'), `${JSON.stringify({ ...view, differing, fraction, picks: hits }, null, 2)}\n`);
      console.log(`reference ${view.name}: ${differing} of ${W * H} pixels differ (${(fraction * 100).toFixed(3)} %), picks ${JSON.stringify(hits)}; pictures in ${outDir}`);

      assert.deepEqual(errors, [], 'no console errors in the viewer');
      assert.ok(hits.building > 20, `only ${hits.building} of 576 picks hit a building`);
      // the draped features lie over the terrain: where the ground shows, they show
      assert.ok(hits.ground >= view.ground, `only ${hits.ground} of 576 picks hit a ground feature (terrain ${hits.terrain})`);
      assert.ok(fraction <= MAX_DIFF, `${(fraction * 100).toFixed(3)} % pixels differ (max ${MAX_DIFF * 100} %)`);
    } finally {
      await page.close();
    }
  });
}
