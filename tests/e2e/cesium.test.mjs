// CesiumJS as a real third-party client of our tiles: it loads the tileset served by
// merian-server in headless Chromium (no Ion, no imagery, no terrain, no globe),
// every tile loads without failure, features carry our properties, and the
// CESIUM_primitive_outline edges are drawn (pixels differ with showOutline off).
// Frames are driven with viewer.render(): scene.render() never advances loading.
// On Helsinki, CesiumJS picks at known screen points the building merian's viewer
// picks there, and a per-building style colours buildings, not whole tiles.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser } from '../support/browser.mjs';
import { cesiumDir, openCesium as openCesiumPage } from '../support/cesium_page.mjs';
import { startServer } from '../support/server.mjs';
import { serverBin } from '../support/paths.mjs';
import { PICK_CAMERA, cameraQuery, viewerPickPoints } from '../support/pick_points.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const fixtureTileset = path.join(here, '..', 'client', 'fixtures', 'tilesets', 'good');
const helsinki = process.env.MERIAN_HELSINKI_TILESET;

const skip = !existsSync(serverBin) ? `merian-server not built (${serverBin})`
  : !existsSync(path.join(cesiumDir, 'Cesium.js')) ? 'npm cesium not installed' : false;

let server;
let browser;
before(async () => {
  if (skip) return;
  const tilesets = { fixture: fixtureTileset };
  if (helsinki && existsSync(path.join(helsinki, 'tileset.json'))) tilesets.helsinki = helsinki;
  server = await startServer({ tilesets, mounts: { '/cesium': cesiumDir } });
  browser = await launchBrowser({ viewport: { width: 800, height: 600 } });
});
after(async () => {
  if (browser) await browser.close();
  if (server) await server.stop();
});

const openCesium = (name, camera = null) => openCesiumPage({ browser, server, name, camera });

// Canvas pixels as RGBA bytes (drawing buffer preserved).
async function pixels(page) {
  return page.evaluate(() => {
    viewer.render();
    const src = viewer.scene.canvas;
    const c = document.createElement('canvas');
    c.width = src.width; c.height = src.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(src, 0, 0);
    return Array.from(ctx.getImageData(0, 0, c.width, c.height).data);
  });
}

// Finds a pixel where scene.pick hits a feature and returns its properties. Each
// scene.pick draws a pick pass, so only pixels that show something (not the white
// background) are tried, spread over the picture.
async function pickSomething(page) {
  return page.evaluate(() => {
    viewer.render();
    const src = viewer.scene.canvas;
    const c = document.createElement('canvas');
    c.width = src.width; c.height = src.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(src, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const candidates = [];
    for (let y = 2; y < c.height - 2; y += 3) {
      for (let x = 2; x < c.width - 2; x += 3) {
        const i = (y * c.width + x) * 4;
        if (d[i] + d[i + 1] + d[i + 2] < 3 * 245) candidates.push([x, y]);
      }
    }
    const sx = src.clientWidth / src.width, sy = src.clientHeight / src.height;
    const step = Math.max(1, Math.floor(candidates.length / 40));
    for (let k = 0; k < candidates.length; k += step) {
      const [x, y] = candidates[k];
      const f = viewer.scene.pick(new Cesium.Cartesian2(x * sx, y * sy));
      if (f instanceof Cesium.Cesium3DTileFeature) {
        const props = {};
        for (const id of f.getPropertyIds()) props[id] = f.getProperty(id);
        return { x, y, props, tried: k / step + 1 };
      }
    }
    return null;
  });
}

async function checkTileset(name, { expectTiles }) {
  const { page, errors, result } = await openCesium(name);
  try {
    assert.deepEqual(result.failures, [], 'no tile failures');
    assert.deepEqual(result.foreign, [], 'no requests beyond merian-server (no Ion)');
    const size = await page.evaluate(() => [viewer.scene.canvas.width, viewer.scene.canvas.height]);
    assert.deepEqual(size, [800, 600], 'Cesium canvas fills the 800×600 container');
    assert.ok(result.tilesLoaded, `tiles loaded within the time limit (${result.frames} frames)`);
    assert.ok(result.loaded.length >= expectTiles, `${result.loaded.length} tiles loaded, expected ≥ ${expectTiles}`);
    assert.ok(result.samples.length > 0, 'some tile became visible');
    let treeSamples = 0;
    for (const s of result.samples) {
      // tree tiles (docs/tile-format.md "Trees"): instanced prototypes (EXT_mesh_gpu_instancing),
      // one row per instance, building "tree:<kind>"
      if (s.url.includes('/tiles/trees/')) treeSamples += 1, assert.match(String(s.building), /^tree:/, `${s.url}: tree row`);
      for (const key of ['source_id', 'name', 'height', 'min_height', 'levels', 'building', 'roof_shape', 'fallbacks']) {
        assert.ok(s.ids.includes(key), `${s.url}: property ${key} in ${s.ids}`);
      }
      assert.match(String(s.source_id), /^(way|relation|node)\/\d+$|.+/);
      // Ground rows (docs/tile-format.md "Ground features") stand at height 0.
      if (String(s.building).startsWith('ground:')) assert.equal(s.height, 0, `${s.url}: ground row height`);
      else assert.ok(Number.isFinite(s.height) && s.height > 0, `${s.url}: height ${s.height}`);
    }
    assert.ok(result.samples.some((s) => !String(s.building).startsWith('ground:') && !s.url.includes('/tiles/trees/')),
      `a building tile became visible: ${result.samples.map((s) => s.url)}`);
    // CesiumJS reads EXT_mesh_gpu_instancing: Helsinki's tree tiles load without a failure
    if (name === 'helsinki') assert.ok(result.loaded.some((u) => u.includes('/tiles/trees/')), `CesiumJS loaded a tree tile (${treeSamples} among the samples)`);
    const hit = await pickSomething(page);
    assert.ok(hit, 'a pick on the canvas hits a building feature');
    assert.ok(typeof hit.props.source_id === 'string' && hit.props.source_id.length > 0, JSON.stringify(hit.props));

    // Outlines: the same view with showOutline off must differ, and the pixels that
    // change must turn lighter (black lines removed), on a noticeable count.
    if (process.env.MERIAN_VIEWER_SCREENSHOT_DIR) await page.screenshot({ path: path.join(process.env.MERIAN_VIEWER_SCREENSHOT_DIR, `cesium-${name}.png`) });
    const withOutline = await pixels(page);
    await page.evaluate(() => { window.ts.showOutline = false; });
    const without = await pixels(page);
    await page.evaluate(() => { window.ts.showOutline = true; });
    const again = await pixels(page);
    let changed = 0, darker = 0, unstable = 0;
    for (let i = 0; i < withOutline.length; i += 4) {
      const a = withOutline[i] + withOutline[i + 1] + withOutline[i + 2];
      const b = without[i] + without[i + 1] + without[i + 2];
      const c = again[i] + again[i + 1] + again[i + 2];
      if (a !== c) unstable += 1;
      if (Math.abs(a - b) > 30) { changed += 1; if (a < b) darker += 1; }
    }
    const total = withOutline.length / 4;
    assert.ok(unstable <= total * 0.001, `rendering is deterministic (${unstable} unstable pixels)`);
    assert.ok(changed >= 100, `outline toggling changes ${changed} pixels (need ≥ 100)`);
    assert.ok(darker >= changed * 0.8, `outlined pixels are darker: ${darker}/${changed}`);
    const relevant = errors.filter((e) => !/net::ERR_|Failed to load resource/.test(e));
    assert.deepEqual(relevant, [], 'no page errors');
    return { ...result, outlinePixels: changed, pick: hit };
  } finally {
    await page.close();
  }
}

test('CesiumJS loads the fixture tileset with properties and outlines', { skip, timeout: 400000 }, async () => {
  const r = await checkTileset('fixture', { expectTiles: 2 });
  console.log(`# cesium fixture: ${r.loaded.length} tiles in ${r.ms.toFixed(0)} ms, ${r.frames} frames, ${r.outlinePixels} outline pixels`);
});

test('CesiumJS loads the Helsinki tileset with properties and outlines', {
  skip: skip || (!helsinki ? 'MERIAN_HELSINKI_TILESET is not set' : false),
  timeout: 400000,
}, async () => {
  assert.ok(existsSync(path.join(helsinki, 'tileset.json')), `no tileset.json in ${helsinki}`);
  const r = await checkTileset('helsinki', { expectTiles: 1 });
  console.log(`# cesium helsinki: ${r.loaded.length} tiles in ${r.ms.toFixed(0)} ms, ${r.frames} frames, ${r.outlinePixels} outline pixels, picked ${r.pick.props.source_id}`);
});

test('CesiumJS picks the building merian picks at known points and styles per building', {
  skip: skip || (!helsinki ? 'MERIAN_HELSINKI_TILESET is not set' : false),
  timeout: 400000,
}, async () => {
  const ours = await browser.newPage();
  let points;
  try {
    await ours.goto(`${server.url}/?tileset=helsinki&${cameraQuery(PICK_CAMERA)}&w=800&h=600`);
    points = await viewerPickPoints(ours, { width: 800, height: 600 });
  } finally {
    await ours.close();
  }
  assert.ok(points.length >= 12, `${points.length} known points (need ≥ 12)`);
  const { page, errors, result } = await openCesium('helsinki', PICK_CAMERA);
  try {
    assert.deepEqual(result.failures, [], 'no tile failures');
    assert.ok(result.tilesLoaded, 'tiles loaded');
    const theirs = await page.evaluate((pts) => {
      viewer.render();
      return pts.map((p) => {
        const f = viewer.scene.pick(new Cesium.Cartesian2(p.x, p.y));
        return f instanceof Cesium.Cesium3DTileFeature ? f.getProperty('source_id') : null;
      });
    }, points);
    const wrong = points.map((p, i) => ({ ...p, cesium: theirs[i] })).filter((p) => p.cesium !== p.source_id);
    assert.deepEqual(wrong, [], `CesiumJS picks the same building at all ${points.length} points`);

    // Per-building style: the colour at each point follows that building's height.
    const colours = await page.evaluate(async (pts) => {
      window.ts.showOutline = false;
      window.ts.style = new Cesium.Cesium3DTileStyle({ color: { conditions: [['${height} > 20', 'color("red")'], ['true', 'color("white")']] } });
      for (let i = 0; i < 5; i++) { viewer.render(); await new Promise((r) => setTimeout(r, 25)); }
      const src = viewer.scene.canvas;
      const c = document.createElement('canvas');
      c.width = src.width; c.height = src.height;
      const ctx = c.getContext('2d');
      ctx.drawImage(src, 0, 0);
      return pts.map((p) => Array.from(ctx.getImageData(p.x, p.y, 1, 1).data.slice(0, 3)));
    }, points);
    const isRed = ([r, g, b]) => r > 1.5 * Math.max(g, b) + 10;
    const styled = points.map((p, i) => ({ ...p, rgb: colours[i], red: isRed(colours[i]) }));
    const tall = styled.filter((p) => p.height > 20).length;
    assert.ok(tall > 0 && tall < styled.length, `both kinds among the points (${tall} of ${styled.length} taller than 20 m)`);
    const miscoloured = styled.filter((p) => p.red !== p.height > 20);
    assert.deepEqual(miscoloured, [], 'red exactly where the building is taller than 20 m');
    const relevant = errors.filter((e) => !/net::ERR_|Failed to load resource/.test(e));
    assert.deepEqual(relevant, [], 'no page errors');
    console.log(`# cesium picks: ${points.length} points agree with merian's viewer, ${tall} styled red (> 20 m)`);
  } finally {
    await page.close();
  }
});
