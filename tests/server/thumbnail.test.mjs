// /thumbnail.png: parameter validation (no renderer needed), then real renders of
// the Helsinki tileset, 8 at once, which must agree byte for byte.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { PNG } from 'pngjs';
import { startServer } from '../support/server.mjs';
import { helsinkiTileset } from '../support/paths.mjs';
import { get, getJson } from './http-helpers.mjs';
import { tilesetOrigin } from '../support/tileset_origin.mjs';

const helsinki = helsinkiTileset();
const haveHelsinki = existsSync(path.join(helsinki, 'tileset.json'));
// Under scripts/test.sh the tileset is always made first: a missing one is a failure there.
const requireHelsinki = Boolean(process.env.MERIAN_HELSINKI_TILESET);

let srv;
let empty;

before(async () => {
  empty = mkdtempSync(path.join(tmpdir(), 'merian-thumb-'));
  writeFileSync(path.join(empty, 'tileset.json'), '{}');
  const tilesets = { empty };
  if (haveHelsinki) tilesets.helsinki = helsinki;
  srv = await startServer({ tilesets });
});
after(async () => {
  await srv?.stop();
  if (empty) rmSync(empty, { recursive: true, force: true });
});


const q = (params) => '/thumbnail.png?' + new URLSearchParams(params).toString();
const cam = { tileset: 'empty', lon: '24.94', lat: '60.17', height: '800' };

test('bad parameters are 400 with a JSON reason naming them', async () => {
  const cases = [
    [{ ...cam, lat: '91' }, /lat/],
    [{ ...cam, lat: 'NaN' }, /lat/],
    [{ ...cam, lon: 'Infinity' }, /lon/],
    [{ ...cam, height: '1e999' }, /height/],
    [{ ...cam, pitch: '-100' }, /pitch/],
    [{ ...cam, fov: '0' }, /fov/],
    [{ ...cam, w: '15' }, /'w'/],
    [{ ...cam, h: '4096' }, /'h'/],
    [{ ...cam, w: '12.5' }, /'w'/],
    [{ ...cam, w: '2048', h: '2048' }, /pixels/],
    [{ ...cam, zoom: '3' }, /zoom/],
    [{ ...cam, width: '256' }, /w and h/],
    [{ ...cam, style: 'no-such-style' }, /unknown style 'no-such-style'/],
    [{ tileset: 'empty', lon: '24.9' }, /lat|height/],
    [{ lon: '24.9', lat: '60', height: '100' }, /tileset/],
    [{ tileset: 'empty', bbox: '25,60,24,61' }, /bbox/],
    [{ tileset: 'empty', bbox: '24,60,25' }, /bbox/],
    [{ ...cam, bbox: '24.9,60.1,25,60.2' }, /not both/],
    [{ ...cam, time: 'yesterday' }, /'time'/],
    [{ ...cam, time: '2026-12-13T25:00Z' }, /'time'/],
    [{ ...cam, time: '2026-12-13T23:00Z' }, /below the horizon/],
  ];
  for (const [params, re] of cases) {
    const r = await getJson(srv.url + q(params));
    assert.equal(r.status, 400, JSON.stringify(params));
    assert.match(r.headers['content-type'], /^application\/json/);
    assert.match(r.json.reason, re, JSON.stringify(params));
  }
  const dup = await getJson(`${srv.url}/thumbnail.png?tileset=empty&lon=1&lat=2&lat=3&height=4`);
  assert.equal(dup.status, 400);
  assert.match(dup.json.reason, /more than once/);
});

test('unknown tileset is 404, and the server keeps serving', async () => {
  const r = await getJson(srv.url + q({ ...cam, tileset: 'atlantis' }));
  assert.equal(r.status, 404);
  assert.match(r.json.reason, /atlantis/);
  assert.equal((await get(`${srv.url}/healthz`)).status, 200);
});

test('Helsinki thumbnails: PNG of the asked size, cache headers, ETag/304', async (t) => {
  if (!haveHelsinki) {
    if (requireHelsinki) assert.fail(`no tileset at ${helsinki}`);
    return t.skip(`no Helsinki tileset at ${helsinki}`);
  }
  const health = await getJson(`${srv.url}/healthz`);
  assert.equal(health.json.thumbnails, true, health.json.thumbnails_reason);
  const { lon, lat } = tilesetOrigin(helsinki);
  const url = srv.url + q({ tileset: 'helsinki', lon, lat, height: 1200, pitch: -60, heading: 20, w: 320, h: 200 });
  const r = await get(url);
  assert.equal(r.status, 200, r.body.toString().slice(0, 300));
  assert.equal(r.headers['content-type'], 'image/png');
  assert.match(r.headers['cache-control'], /^public, max-age=\d+$/);
  const png = PNG.sync.read(r.body);
  assert.equal(png.width, 320);
  assert.equal(png.height, 200);
  const colours = new Set();
  for (let i = 0; i < png.data.length; i += 4 * 97) colours.add(png.data.readUInt32BE(i));
  assert.ok(colours.size > 3, `a picture, not a flat fill (${colours.size} colours sampled)`);
  assert.equal((await get(url, { 'If-None-Match': r.headers.etag })).status, 304);

  const box = await get(srv.url + q({ tileset: 'helsinki', bbox: [lon - 0.01, lat - 0.005, lon + 0.01, lat + 0.005].join(','), w: 64, h: 48 }));
  assert.equal(box.status, 200, box.body.toString().slice(0, 300));
  const bpng = PNG.sync.read(box.body);
  assert.deepEqual([bpng.width, bpng.height], [64, 48]);

  // time= lights the view from the sun (NREL SPA) over it: the tone bands of a
  // morning and an afternoon differ from each other and from the style's fixed light.
  const view = { tileset: 'helsinki', lon, lat: lat - 0.02, height: 1200, pitch: -45, w: 512, h: 512 };
  const [fixed, morning, afternoon] = await Promise.all([
    get(srv.url + q(view)),
    get(srv.url + q({ ...view, time: '2026-06-21T06:00Z' })),
    get(srv.url + q({ ...view, time: '2026-06-21T14:00+00:00' })),
  ]);
  for (const r of [fixed, morning, afternoon]) assert.equal(r.status, 200, r.body.toString().slice(0, 300));
  assert.ok(!morning.body.equals(afternoon.body), 'the sun moved');
  assert.ok(!morning.body.equals(fixed.body), 'time= overrides the style light');
});

test('8 concurrent thumbnails all succeed with identical bytes', async (t) => {
  if (!haveHelsinki) {
    if (requireHelsinki) assert.fail(`no tileset at ${helsinki}`);
    return t.skip(`no Helsinki tileset at ${helsinki}`);
  }
  const { lon, lat } = tilesetOrigin(helsinki);
  const url = srv.url + q({ tileset: 'helsinki', lon, lat, height: 900, pitch: -50, w: 256, h: 256 });
  const results = await Promise.all(Array.from({ length: 8 }, () => get(url)));
  for (const r of results) assert.equal(r.status, 200, r.body.toString().slice(0, 300));
  for (const r of results.slice(1)) assert.ok(r.body.equals(results[0].body), 'identical PNG bytes');
  // Mixed with bad requests and static files at the same time.
  const mixed = await Promise.all([
    get(url), get(srv.url + q({ ...cam, lat: '-95' })), get(`${srv.url}/healthz`), get(url),
  ]);
  assert.deepEqual(mixed.map((r) => r.status), [200, 400, 200, 200]);
  assert.ok(mixed[3].body.equals(results[0].body));
});

test('a full render queue answers 503 with Retry-After, and recovers', async (t) => {
  if (!haveHelsinki) {
    if (requireHelsinki) assert.fail(`no tileset at ${helsinki}`);
    return t.skip(`no Helsinki tileset at ${helsinki}`);
  }
  const busy = await startServer({ tilesets: { helsinki }, args: ['--thumbnail-concurrency', '1', '--thumbnail-queue', '0'] });
  try {
    const { lon, lat } = tilesetOrigin(helsinki);
    const url = busy.url + q({ tileset: 'helsinki', lon, lat, height: 900, pitch: -50, w: 1024, h: 1024 });
    const results = await Promise.all(Array.from({ length: 6 }, () => get(url)));
    const codes = results.map((r) => r.status);
    assert.ok(codes.includes(200), `one render went through: ${codes}`);
    assert.ok(codes.includes(503), `the others were turned away: ${codes}`);
    for (const r of results.filter((x) => x.status === 503)) {
      assert.equal(r.headers['retry-after'], '1');
      assert.match(JSON.parse(r.body).reason, /queue full/);
    }
    assert.ok(codes.every((c) => c === 200 || c === 503), `${codes}`);
    assert.equal((await get(url)).status, 200, 'serves again once idle');
  } finally {
    await busy.stop();
  }
});
