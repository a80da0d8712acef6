// The browser viewer end to end: merian-server serves the client, the tileset and
// the Draco decoder; headless Chromium (SwiftShader WebGL2) opens the page.
// Checks: whenIdle resolves with every selected tile drawn, the canvas is not
// blank, no console errors, a click on a building shows its properties, the
// attribution is visible, rendering is on demand, the panel edits the live
// style, broken tilesets fail visibly without crashing.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser, collectPageErrors } from '../support/browser.mjs';
import { startServer } from '../support/server.mjs';
import { serverBin } from '../support/paths.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const fixtures = path.join(here, '..', 'client', 'fixtures', 'tilesets');
const helsinki = process.env.MERIAN_HELSINKI_TILESET;
const haveHelsinki = Boolean(helsinki && existsSync(path.join(helsinki, 'tileset.json')));
const skip = !existsSync(serverBin) ? `merian-server not built (${serverBin})` : false;
const W = 800, H = 600;
async function newPage() {
  return browser.newPage();
}

let server;
let browser;
before(async () => {
  if (skip) return;
  const tilesets = {
    fixture: path.join(fixtures, 'good'),
    broken: path.join(fixtures, 'broken-content'),
    notjson: path.join(fixtures, 'not-json'),
  };
  if (haveHelsinki) tilesets.helsinki = helsinki;
  server = await startServer({ tilesets });
  browser = await launchBrowser({ viewport: { width: W + 40, height: H + 40 } });
});
after(async () => {
  if (browser) await browser.close();
  if (server) await server.stop();
});

async function open(query) {
  const page = await newPage();
  const errors = collectPageErrors(page);
  await page.goto(`${server.url}/?${query}`);
  return { page, errors };
}

const whenIdle = (page) => page.evaluate(() => window.merianViewer.whenIdle());

// Canvas statistics from a screenshot of the canvas element.
async function canvasStats(page) {
  return page.evaluate(() => {
    const src = document.getElementById('merian-canvas');
    const c = document.createElement('canvas');
    c.width = src.width; c.height = src.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(src, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const colours = new Map();
    for (let i = 0; i < d.length; i += 4) {
      const k = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2];
      colours.set(k, (colours.get(k) || 0) + 1);
    }
    const top = Math.max(...colours.values());
    let hash = 2166136261; // FNV-1a over every byte
    for (let i = 0; i < d.length; i++) hash = Math.imul(hash ^ d[i], 16777619) >>> 0;
    return { width: c.width, height: c.height, colours: colours.size, dominantShare: top / (d.length / 4), hash };
  });
}

async function checkViewer(name, query, { minDrawn }) {
  const { page, errors } = await open(query);
  try {
    const t0 = Date.now();
    const summary = await whenIdle(page);
    const idleMs = Date.now() - t0;
    assert.equal(summary.failed, 0, `no failed tiles: ${summary.errors}`);
    assert.ok(summary.drawn >= minDrawn, `${summary.drawn} tiles drawn, expected ≥ ${minDrawn}`);
    assert.equal(summary.drawn, summary.selected, 'every selected tile is drawn');

    const size = await page.evaluate(() => { const c = document.getElementById('merian-canvas'); return [c.width, c.height, c.clientWidth, c.clientHeight]; });
    assert.deepEqual(size, [W, H, W, H], 'w/h fix the canvas size');
    const stats = await canvasStats(page);
    // NPR pictures have few colours: ask for background plus at least two tones,
    // covering a visible share of the canvas.
    assert.ok(stats.colours >= 3, `canvas shows ${stats.colours} colours`);
    assert.ok(stats.dominantShare < 0.998, `canvas is not one flat colour (${stats.dominantShare})`);
    if (process.env.MERIAN_VIEWER_SCREENSHOT_DIR) await page.locator('#merian-canvas').screenshot({ path: path.join(process.env.MERIAN_VIEWER_SCREENSHOT_DIR, `viewer-${name}.png`) });

    // Attribution always shown.
    const attribution = page.locator('#merian-attribution');
    assert.ok(await attribution.isVisible());
    assert.match(await attribution.textContent(), /© OpenStreetMap contributors/);

    // Click a building roof: the info box shows that building's properties.
    const roofs = await page.evaluate(() => window.merianViewer.roofPoints(30));
    assert.ok(roofs.length > 0, 'some roof is on screen');
    let picked = null;
    for (const r of roofs) {
      const hit = await page.evaluate(([x, y]) => window.merianViewer.pick(x, y), [r.x, r.y]);
      if (hit) { picked = { ...r, hit }; break; }
    }
    assert.ok(picked, 'pick() on a roof centre finds a feature');
    await page.evaluate(() => window.merianViewer.pick(-10, -10)); // clears the box
    const box = await page.locator('#merian-canvas').boundingBox();
    await page.mouse.click(box.x + picked.x, box.y + picked.y);
    const info = page.locator('.merian-info');
    await info.waitFor({ state: 'visible', timeout: 5000 });
    const shownId = await info.locator('dd[data-property="source_id"]').textContent();
    assert.equal(shownId, picked.hit.properties.source_id);
    assert.ok(shownId.length > 0);
    const shownHeight = Number(await info.locator('dd[data-property="height"]').textContent());
    assert.ok(Math.abs(shownHeight - picked.hit.properties.height) < 0.01);

    // Render on demand: no frames while nothing changes.
    const f0 = await page.evaluate(() => window.merianViewer.frames);
    await page.waitForTimeout(600);
    const f1 = await page.evaluate(() => window.merianViewer.frames);
    assert.equal(f1, f0, 'no frames drawn while idle');

    // The panel edits the live style: 2 tones redraws a different picture.
    const before = await canvasStats(page);
    await page.selectOption('.merian-panel select[name="tones"]', '2');
    await whenIdle(page);
    assert.equal(await page.evaluate(() => window.merianViewer.style.tones.colors.length), 2);
    const after = await canvasStats(page);
    assert.notEqual(after.hash, before.hash, 'tone count change changes the picture');
    await page.locator('.merian-panel input[name="light-azimuth"]').fill('140');
    await whenIdle(page);
    const lit = await canvasStats(page);
    assert.notEqual(lit.hash, after.hash, 'light azimuth change changes the picture');
    await page.locator('.merian-panel input[name="edge-strength"]').fill('0');
    await whenIdle(page);
    assert.equal(await page.evaluate(() => window.merianViewer.style.edges.strength), 0);
    assert.notEqual((await canvasStats(page)).hash, lit.hash, 'edge strength change changes the picture');
    await page.locator('.merian-panel input[name="tone-0"]').fill('#ff0000');
    await whenIdle(page);
    assert.deepEqual(await page.evaluate(() => window.merianViewer.style.tones.colors[0]), [1, 0, 0]);
    // The sun's date/time: midsummer 10:20 UT over the view is high in the south.
    await page.locator('.merian-panel input[name="sun-date"]').fill('2026-06-21');
    await page.locator('.merian-panel input[name="sun-time"]').fill(String(10 * 60 + 20));
    await whenIdle(page);
    const sunLit = await page.evaluate(() => window.merianViewer.style.light.direction);
    assert.ok(sunLit[1] < -0.4 && sunLit[2] > 0.75, `sun direction ${sunLit}`);

    // An invalid style is refused with the reasons, the picture stays.
    const refused = await page.evaluate(() => { const s = window.merianViewer.style; s.tones.colors = []; return window.merianViewer.setStyle(s); });
    assert.equal(refused.ok, false);
    assert.match(refused.error, /tones/);
    assert.equal(await page.evaluate(() => window.merianViewer.style.tones.colors.length), 2);

    // A feature style (docs/styling.md): meta reaches the picked feature's properties;
    // show false hides every feature from the picture and from picking.
    const withMeta = await page.evaluate(([x, y]) => {
      const s = window.merianViewer.style;
      s.features = { meta: { what: "'id ' + ${source_id}" } };
      const r = window.merianViewer.setStyle(s);
      return r.ok ? window.merianViewer.pick(x, y) : r;
    }, [picked.x, picked.y]);
    assert.ok(withMeta && withMeta.properties, JSON.stringify(withMeta));
    assert.equal(withMeta.properties['meta.what'], `id ${withMeta.properties.source_id}`);
    await page.evaluate(() => { const s = window.merianViewer.style; s.features = { show: false }; window.merianViewer.setStyle(s); });
    await whenIdle(page);
    assert.equal(await page.evaluate(([x, y]) => window.merianViewer.pick(x, y), [picked.x, picked.y]), null, 'a hidden feature is not picked');
    await page.evaluate(() => { const s = window.merianViewer.style; delete s.features; window.merianViewer.setStyle(s); });
    await whenIdle(page);

    assert.deepEqual(errors, [], 'no console errors');
    const frameMs = await page.evaluate(() => window.merianViewer.measureFrames(5));
    const tiles = await page.evaluate(() => window.merianViewer.tileStats());
    return { summary, idleMs, colours: stats.colours, picked, frameMs, tiles };
  } finally {
    await page.close();
  }
}

test('viewer shows the fixture tileset, picks, attributes', { skip, timeout: 180000 }, async () => {
  const r = await checkViewer('fixture', `tileset=fixture&w=${W}&h=${H}`, { minDrawn: 2 });
  console.log(`# viewer fixture: idle after ${r.idleMs} ms, ${r.summary.frames} frames, ${r.frameMs.toFixed(1)} ms per frame`);
});

test('viewer shows Helsinki, picks, attributes', {
  skip: skip || (helsinki ? false : 'MERIAN_HELSINKI_TILESET is not set'),
  timeout: 300000,
}, async () => {
  assert.ok(haveHelsinki, `no tileset.json in ${helsinki}`);
  const r = await checkViewer('helsinki', `tileset=helsinki&w=${W}&h=${H}`, { minDrawn: 1 });
  console.log(`# viewer helsinki ${W}x${H}: ${r.summary.drawn} tiles (${(r.tiles.bytes / 1e3).toFixed(0)} kB), idle after ${r.idleMs} ms, ${r.frameMs.toFixed(1)} ms per frame (SwiftShader), picked ${r.picked.hit.properties.source_id}`);
});

test('camera from URL parameters is the camera reported', { skip, timeout: 120000 }, async () => {
  const { page, errors } = await open(`tileset=fixture&lon=24.945&lat=60.168&height=300&heading=10&pitch=-35&fov=50&w=${W}&h=${H}`);
  try {
    await whenIdle(page);
    const cam = await page.evaluate(() => window.merianViewer.camera);
    assert.ok(Math.abs(cam.lon - 24.945) < 1e-7 && Math.abs(cam.lat - 60.168) < 1e-7, JSON.stringify(cam));
    assert.ok(Math.abs(cam.height - 300) < 1e-3);
    assert.equal(cam.heading, 10); assert.equal(cam.pitch, -35); assert.equal(cam.fov, 50);
    // Wheel zoom moves the camera toward the cursor (lower) and redraws.
    const box = await page.locator('#merian-canvas').boundingBox();
    await page.mouse.move(box.x + W / 2, box.y + H / 2);
    await page.mouse.wheel(0, -300);
    await whenIdle(page);
    const zoomed = await page.evaluate(() => window.merianViewer.camera);
    assert.ok(zoomed.height < cam.height, `zoom in lowers the eye (${zoomed.height})`);
    // Left drag pans: height, heading and pitch unchanged, position moved.
    await page.mouse.move(box.x + 300, box.y + 400);
    await page.mouse.down();
    await page.mouse.move(box.x + 400, box.y + 350, { steps: 4 });
    await page.mouse.up();
    await whenIdle(page);
    const panned = await page.evaluate(() => window.merianViewer.camera);
    assert.ok(Math.abs(panned.height - zoomed.height) < 0.01);
    assert.ok(Math.abs(panned.lon - zoomed.lon) + Math.abs(panned.lat - zoomed.lat) > 1e-7);
    assert.equal(panned.pitch, zoomed.pitch);
    // Right drag orbits: heading turns with a horizontal drag, pitch stays clamped.
    await page.mouse.move(box.x + 400, box.y + 300);
    await page.mouse.down({ button: 'right' });
    await page.mouse.move(box.x + 560, box.y + 150, { steps: 4 });
    await page.mouse.up({ button: 'right' });
    await whenIdle(page);
    const orbited = await page.evaluate(() => window.merianViewer.camera);
    assert.ok(Math.abs(orbited.heading - panned.heading) > 5, `heading ${panned.heading} → ${orbited.heading}`);
    assert.ok(orbited.pitch <= -3 && orbited.pitch >= -90, `pitch ${orbited.pitch}`);
    assert.notEqual(orbited.pitch, panned.pitch);
    // The address bar follows the camera; reloading it restores the view.
    await page.waitForFunction((h) => new URLSearchParams(location.search).get('heading') === String(h), Number(orbited.heading.toFixed(2)), { timeout: 5000 });
    await page.reload();
    await whenIdle(page);
    const reloaded = await page.evaluate(() => window.merianViewer.camera);
    for (const k of ['lon', 'lat']) assert.ok(Math.abs(reloaded[k] - orbited[k]) < 1e-6, `${k} ${reloaded[k]} vs ${orbited[k]}`);
    assert.ok(Math.abs(reloaded.height - orbited.height) < 0.01);
    assert.ok(Math.abs(reloaded.heading - orbited.heading) < 0.01 && Math.abs(reloaded.pitch - orbited.pitch) < 0.01);
    assert.deepEqual(errors, []);
  } finally {
    await page.close();
  }
});

test('a tileset with a broken tile loads the rest and reports the failure', { skip, timeout: 120000 }, async () => {
  const { page, errors } = await open(`tileset=broken&w=${W}&h=${H}`);
  try {
    const s = await whenIdle(page);
    assert.equal(s.failed, 1);
    assert.equal(s.drawn, 1);
    assert.match(s.errors[0], /tiles\/1\/0\/0.glb/);
    assert.match(await page.locator('#merian-status').textContent(), /1 failed/);
    assert.deepEqual(errors.filter((e) => !/Failed to load resource/.test(e)), []);
  } finally {
    await page.close();
  }
});

test('an unreadable tileset.json fails visibly in the page', { skip, timeout: 60000 }, async () => {
  // '': no tileset= and several served — the page asks for one.
  for (const q of ['tileset=notjson', 'tileset=nosuchtileset', 'lon=abc', '']) {
    const { page } = await open(q);
    try {
      const err = await page.evaluate(() => window.merianViewer.whenIdle().then(() => null, (e) => e.message));
      assert.ok(err, `${q}: whenIdle rejects`);
      const msg = page.locator('#merian-message');
      assert.ok(await msg.isVisible(), `${q}: message shown`);
      assert.match(await msg.textContent(), /tileset|lon/);
      assert.ok(await page.locator('#merian-attribution').isVisible());
    } finally {
      await page.close();
    }
  }
});

test('missing WebGL2 fails visibly', { skip, timeout: 60000 }, async () => {
  const page = await newPage();
  try {
    await page.addInitScript(() => {
      const orig = HTMLCanvasElement.prototype.getContext;
      HTMLCanvasElement.prototype.getContext = function (type, ...a) { return type === 'webgl2' ? null : orig.call(this, type, ...a); };
    });
    await page.goto(`${server.url}/?tileset=fixture`);
    const err = await page.evaluate(() => window.merianViewer.whenIdle().then(() => null, (e) => e.message));
    assert.match(err, /WebGL2/);
    assert.match(await page.locator('#merian-message').textContent(), /WebGL2/);
  } finally {
    await page.close();
  }
});

test('w/h fix the canvas size whatever the device pixel ratio', { skip, timeout: 60000 }, async () => {
  const hiDpi = await launchBrowser({ deviceScaleFactor: 2, viewport: { width: 700, height: 500 } });
  try {
    const page = await hiDpi.newPage();
    await page.goto(`${server.url}/?tileset=fixture&w=321&h=123`);
    await whenIdle(page);
    const size = await page.evaluate(() => { const c = document.getElementById('merian-canvas'); return [devicePixelRatio, c.width, c.height, c.clientWidth, c.clientHeight]; });
    assert.deepEqual(size, [2, 321, 123, 321, 123]);
    // Without w/h the canvas follows the window at the device pixel ratio.
    await page.goto(`${server.url}/?tileset=fixture`);
    await whenIdle(page);
    const full = await page.evaluate(() => { const c = document.getElementById('merian-canvas'); return [c.width, c.height]; });
    assert.deepEqual(full, [1400, 1000]);
  } finally {
    await hiDpi.close();
  }
});
