// The whole city in view (docs/rendering.md "Tile selection", docs/tile-format.md
// "Levels"): on Helsinki replicated 3 × 3, the OSMesa renderer's top-down overview
// shows buildings on at least 0.9 × the share of the view the input footprints
// cover, no view along the zoom-out path draws more than TILES_BOUND tiles, and no
// view draws a tile together with one of its ancestors. Pictures and selections come
// from merian-render-bench, as in scripts/bench/lod.mjs (the full benchmark). In the
// browser: the viewer's default camera shows buildings, and its overview agrees with
// /thumbnail.png as the reference pictures do (≤ 1 % pixels).
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { PNG } from 'pngjs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { cameraFromGeodetic } from '../../client/src/core/camera.js';
import { cityView, renderer, zoomPath } from '../../scripts/bench/lod.mjs';
import { maskStyle, buildingMask, share, differing, footprintTriangles, footprintShare } from '../../scripts/bench/lod_metrics.mjs';
import { startServer } from '../support/server.mjs';
import { launchBrowser, collectPageErrors } from '../support/browser.mjs';
import { buildDir, cityTileset, repoRoot } from '../support/paths.mjs';

const bench = path.join(buildDir, 'server', 'src', 'render', 'merian-render-bench');
const dir = cityTileset();
const skip = (!existsSync(bench) && `not built: ${bench}`) || (!existsSync(path.join(dir, 'tileset.json')) && `no tileset at ${dir}`);

const SIZE = [256, 256];
const MAX_SSE = 16; // config/styles/default.json
// Measured on the 3 × 3 city at 256 × 256: at most 13 tiles along the path (10, 10,
// 13, 1, 1, 1 from 300 m up: the overview is the root alone); the trees' 500 m squares
// refine in below about 1 km (without them 2, 2, 4, 1, 1, 1). The bound leaves room for
// changes of the tiler's measured errors, far below the goal's 100. The overview's
// building pixels measured 1.23 × the footprint share (goal 0.9).
const TILES_BOUND = 24;

const tmp = mkdtempSync(path.join(tmpdir(), 'merian-lod-city-'));
after(() => rmSync(tmp, { recursive: true, force: true }));

function setup() {
  const file = path.join(dir, 'tileset.json');
  const json = JSON.parse(readFileSync(file, 'utf8'));
  const city = cityView(json, 'file://' + file);
  const style = JSON.parse(readFileSync(path.join(repoRoot, 'config', 'styles', 'default.json'), 'utf8'));
  return { json, city, style };
}

test('top-down overview: building pixels cover at least 0.9 × the footprints\' share of the view', { skip }, async () => {
  const { city, style } = setup();
  const r = await renderer(dir, tmp, SIZE, { mask: maskStyle(style) }, [MAX_SSE]);
  const view = { lon: city.lon, lat: city.lat, height: city.height, fov: city.fov };
  let mask;
  try {
    mask = share(buildingMask(await r.picture(view, 'mask', MAX_SSE)));
  } finally {
    await r.stop();
  }
  const cam = cameraFromGeodetic({ ...view, heading: 0, pitch: -90 }, city.tree.rootTransform, SIZE[0], SIZE[1]);
  const footprints = footprintShare(await footprintTriangles(dir), cam.clip, SIZE[0], SIZE[1]);
  console.log(`# overview from ${city.height.toFixed(0)} m: building pixels ${(100 * mask).toFixed(2)} %, footprints ${(100 * footprints).toFixed(2)} % of the view`);
  assert.ok(footprints > 0.01, `the footprints cover ${footprints} of the view`);
  assert.ok(mask >= 0.9 * footprints, `building pixels ${mask} < 0.9 × footprint share ${footprints}`);
});

test(`zoom-out path: at most ${TILES_BOUND} tiles drawn, never a tile with its ancestor`, { skip }, async () => {
  const { json, city, style } = setup();
  const r = await renderer(dir, tmp, SIZE, { picture: style }, [MAX_SSE]);
  await r.stop(); // selections only: merian-render-bench --select
  // tileset.json tiles: parent of each tile, tile of each content URI
  const parent = new Map(), byUri = new Map();
  const walk = (t) => {
    if (t.content) byUri.set(t.content.uri, t);
    for (const c of t.children || []) { parent.set(c, t); walk(c); }
  };
  walk(json.root);
  const ancestors = (uri) => {
    const out = [];
    for (let t = parent.get(byUri.get(uri)); t; t = parent.get(t)) if (t.content) out.push(t.content.uri);
    return out;
  };
  const counts = [];
  for (const height of zoomPath(300, city.height, 6)) {
    const sel = r.select({ lon: city.lon, lat: city.lat, height, fov: city.fov }, MAX_SSE);
    counts.push(sel.length);
    assert.ok(sel.length > 0, `nothing drawn from ${height.toFixed(0)} m`);
    assert.ok(sel.length <= TILES_BOUND, `${sel.length} tiles from ${height.toFixed(0)} m`);
    const drawn = new Set(sel);
    for (const uri of sel) for (const a of ancestors(uri)) assert.ok(!drawn.has(a), `${uri} drawn with its ancestor ${a}`);
  }
  console.log(`# tiles drawn along the path: ${counts.join(', ')}`);
});

test('browser: the default camera shows the city, the overview agrees with the thumbnail', { skip, timeout: 300000 }, async () => {
  const { city } = setup();
  const [W, H] = SIZE;
  const server = await startServer({ tilesets: { city: dir } });
  const context = await launchBrowser({ viewport: { width: 800, height: 700 }, deviceScaleFactor: 1 });
  try {
    const page = await context.newPage();
    const errors = collectPageErrors(page);
    const open = async (query) => {
      await page.goto(`${server.url}/?${query}`);
      await page.waitForFunction(() => window.merianViewer && typeof window.merianViewer.whenIdle === 'function', null, { timeout: 60000 });
      return page.evaluate(() => window.merianViewer.whenIdle());
    };
    const whole = await open(new URLSearchParams({ tileset: 'city', w: String(W), h: String(H) }).toString());
    const hits = await page.evaluate(() => {
      let n = 0;
      const rect = document.querySelector('canvas').getBoundingClientRect();
      for (let y = 0; y < 16; y++) for (let x = 0; x < 16; x++) if (window.merianViewer.pick(((x + 0.5) * rect.width) / 16, ((y + 0.5) * rect.height) / 16)) n++;
      return n;
    });
    console.log(`# default camera: ${whole.drawn} tiles drawn, ${hits}/256 picks hit buildings`);
    assert.ok(whole.drawn > 0 && hits > 0, `default camera: ${whole.drawn} tiles, ${hits} picks on buildings`);

    const camera = { lon: city.lon, lat: city.lat, height: city.height, heading: 0, pitch: -90, fov: city.fov };
    const query = new URLSearchParams({ tileset: 'city', style: 'default', w: String(W), h: String(H), ...Object.fromEntries(Object.entries(camera).map(([k, v]) => [k, String(v)])) }).toString();
    await open(query);
    const dataUrl = await page.evaluate(() => document.querySelector('canvas').toDataURL('image/png'));
    const webgl = PNG.sync.read(Buffer.from(dataUrl.split(',')[1], 'base64'));
    const res = await fetch(`${server.url}/thumbnail.png?${query}`);
    assert.equal(res.status, 200);
    const osmesa = PNG.sync.read(Buffer.from(await res.arrayBuffer()));
    const d = differing(webgl, osmesa);
    console.log(`# overview: ${(100 * d).toFixed(3)} % pixels differ between the viewer and the thumbnail`);
    assert.ok(d <= 0.01, `${(100 * d).toFixed(3)} % pixels differ`);
    assert.deepEqual(errors, [], 'no console errors in the viewer');
  } finally {
    await context.close();
    await server.stop();
  }
});
