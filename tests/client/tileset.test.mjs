// client/src/core/tileset.js: validation, traversal by screen-space error, frustum
// culling, load states, failures as events, queue concurrency and LRU eviction.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { readFileSync } from 'node:fs';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { loadTileset, createTileset, TileState } from '../../client/src/core/tileset.js';
import { lookAt, perspective, multiply } from '../../client/src/core/mat4.js';
import { parseGlb } from '../../client/src/core/glb.js';
import { makeFileFetch } from './helpers/file_fetch.mjs';
import { dracoDecoder } from './helpers/glb_builder.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const tilesetUrl = (name) => pathToFileURL(path.join(here, 'fixtures/tilesets', name, 'tileset.json')).href;
const readJson = (name) => JSON.parse(readFileSync(fileURLToPath(tilesetUrl(name)), 'utf8'));
const draco = await dracoDecoder();
const parseContent = async (buffer, tile) => parseGlb(buffer, { draco, name: tile.contentUri });

function view(eye, target, { height = 600, width = 800, fovDeg = 45, maxSse = 16 } = {}) {
  const fovY = (fovDeg * Math.PI) / 180;
  const v = lookAt(eye, target, [0, 0, 1]);
  const p = perspective(fovY, width / height, 1, 1e5);
  return { eye, clip: multiply(p, v), viewportHeight: height, fovY, maxSse };
}

// Repeats update() until the selection is idle (loads complete).
async function settle(ts, v, limit = 200) {
  let s;
  for (let i = 0; i < limit; i++) {
    s = ts.update(v);
    if (s.idle) return s;
    await new Promise((r) => setTimeout(r, 1));
  }
  throw new Error('did not settle');
}

test('good tileset: both leaves load, contents parsed, events fired', async () => {
  const events = [];
  const r = await loadTileset(tilesetUrl('good'), { fetch: makeFileFetch(), parseContent });
  assert.ok(r.ok, r.error);
  const ts = r.value;
  ts.on('tileloaded', (e) => events.push(['loaded', e.tile.contentUri]));
  ts.on('tilefailed', (e) => events.push(['failed', e.tile.contentUri]));
  const s = await settle(ts, view([0, -300, 200], [0, 0, 0]));
  assert.equal(s.selected.length, 2);
  assert.equal(s.failed, 0);
  for (const t of s.selected) {
    assert.equal(t.state, TileState.LOADED);
    assert.equal(t.content.featureCount, 3);
  }
  assert.deepEqual(events.map((e) => e[0]), ['loaded', 'loaded']);
  // Tile transforms below the root: content matrix = translation * Y_UP_TO_Z_UP.
  const left = s.selected.find((t) => t.contentUri === 'tiles/1/0/0.glb');
  assert.deepEqual(Array.from(left.contentMatrix), [1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, -100, 0, 0, 1]);
  assert.deepEqual(left.box.center, [-100 + 13, 6, 15]);
});

test('screen-space error: far away the root is not refined, close up it is', async () => {
  const r = createTileset(readJson('good'), tilesetUrl('good'));
  assert.ok(r.ok, r.error);
  const ts = r.value;
  // sse = 30 * 600 / (2 d tan 22.5°) = 16 at d ≈ 1358 m from the root box.
  const k = 600 / (2 * Math.tan(Math.PI / 8));
  const dLimit = (30 * k) / 16;
  const near = ts.update(view([0, -(200 + dLimit - 50), 0], [0, 0, 0]));
  assert.equal(near.selected.length, 2);
  assert.ok(Math.abs(ts.root.sse - (30 * k) / (dLimit - 50)) < 1e-6);
  const far = ts.update(view([0, -(200 + dLimit + 50), 0], [0, 0, 0]));
  assert.equal(far.selected.length, 0, 'root has no content and is not refined');
  // maxSse from the view: a larger threshold refines less.
  const strict = ts.update({ ...view([0, -(200 + dLimit - 50), 0], [0, 0, 0]), maxSse: 64 });
  assert.equal(strict.selected.length, 0);
});

test('frustum culling skips tiles behind the camera or off to the side', async () => {
  const ts = createTileset(readJson('good'), tilesetUrl('good')).value;
  // Looking east from x = 50: only the right leaf (x = 100) is ahead.
  const s = ts.update(view([50, 6, 15], [1000, 6, 15]));
  assert.deepEqual(s.selected.map((t) => t.contentUri), ['tiles/1/1/0.glb']);
  const back = ts.update(view([0, -300, 200], [0, -600, 200]));
  assert.equal(back.selected.length, 0);
});

test('missing and broken contents end FAILED with events, others load', async () => {
  for (const [name, bad, pattern] of [['missing-content', 'tiles/1/1/0.glb', /HTTP 404/], ['broken-content', 'tiles/1/0/0.glb', /tiles\/1\/0\/0.glb: .*(truncated|runs past|shorter)/]]) {
    const failures = [];
    const r = await loadTileset(tilesetUrl(name), { fetch: makeFileFetch(), parseContent });
    assert.ok(r.ok, r.error);
    r.value.on('tilefailed', (e) => failures.push(e));
    const s = await settle(r.value, view([0, -300, 200], [0, 0, 0]));
    assert.equal(s.failed, 1, name);
    const failed = s.selected.find((t) => t.state === TileState.FAILED);
    assert.equal(failed.contentUri, bad);
    assert.match(failed.error, pattern);
    assert.equal(failures.length, 1);
    assert.equal(s.selected.filter((t) => t.state === TileState.LOADED).length, 1);
    // Failed tiles are not retried: a further update requests nothing.
    const before = r.value.stats.requested;
    r.value.update(view([0, -300, 200], [0, 0, 0]));
    assert.equal(r.value.stats.requested, before);
  }
});

test('broken tileset.json files give error values naming the reason', async () => {
  const cases = {
    'not-json': /does not parse/,
    'no-root': /root tile missing/,
    'bad-box': /tile root\/0: boundingVolume.box must be 12/,
    'bad-transform': /tile root\/0: transform must be 16/,
    'bad-refine': /refine MERGE/,
    'no-version': /asset.version missing/,
    'singular-root': /not invertible/,
    'does-not-exist': /HTTP 404/,
  };
  for (const [name, pattern] of Object.entries(cases)) {
    const r = await loadTileset(tilesetUrl(name), { fetch: makeFileFetch() });
    assert.equal(r.ok, false, name);
    assert.match(r.error, pattern, name);
  }
  const r = await loadTileset('x', { fetch: async () => { throw new Error('network down'); }, baseUrl: 'http://localhost/' });
  assert.match(r.error, /request failed: network down/);
});

test('tile states pass QUEUED → LOADING → PARSING → LOADED; concurrency is bounded', async () => {
  const json = synthetic(12);
  let inFlight = 0;
  let maxInFlight = 0;
  const seen = new Map();
  const fetch = async () => {
    inFlight += 1;
    maxInFlight = Math.max(maxInFlight, inFlight);
    await new Promise((r) => setTimeout(r, 2));
    inFlight -= 1;
    return { ok: true, status: 200, arrayBuffer: async () => new ArrayBuffer(8) };
  };
  const ts = createTileset(json, 'http://localhost/t/tileset.json', {
    fetch,
    maxConcurrent: 3,
    parseContent: async (buf, tile) => {
      seen.set(tile.id, [...(seen.get(tile.id) || []), tile.state]);
      return { ok: true, value: { n: buf.byteLength }, warnings: [] };
    },
  }).value;
  const first = ts.update(view([0, 0, 500], [0, 1, 0], { fovDeg: 120 }));
  assert.equal(first.selected.length, 12);
  const states = first.selected.map((t) => t.state);
  assert.equal(states.filter((s) => s === TileState.LOADING).length, 3);
  assert.equal(states.filter((s) => s === TileState.QUEUED).length, 9);
  const s = await settle(ts, view([0, 0, 500], [0, 1, 0], { fovDeg: 120 }));
  assert.equal(s.selected.length, 12);
  assert.ok(maxInFlight <= 3);
  for (const states of seen.values()) assert.deepEqual(states, [TileState.PARSING]);
});

test('LRU cache unloads least recently used tiles beyond the limit and disposes them', async () => {
  const json = synthetic(12);
  const disposed = [];
  const ts = createTileset(json, 'http://localhost/t/tileset.json', {
    fetch: async () => ({ ok: true, status: 200, arrayBuffer: async () => new ArrayBuffer(100) }),
    maxCachedTiles: 4,
    disposeContent: (tile) => disposed.push(tile.id),
  }).value;
  // Look at the west half, then the east half.
  const west = view([-600, 0, 300], [-600, 300, 0], { fovDeg: 40 });
  const east = view([600, 0, 300], [600, 300, 0], { fovDeg: 40 });
  const a = await settle(ts, west);
  assert.ok(a.selected.length >= 2 && a.selected.length < 12, `${a.selected.length}`);
  const b = await settle(ts, east);
  const loaded = ts.tiles.filter((t) => t.state === TileState.LOADED);
  assert.ok(loaded.length <= Math.max(4, b.selected.length));
  for (const t of b.selected) assert.equal(t.state, TileState.LOADED, 'selected tiles are never evicted');
  assert.ok(disposed.length > 0);
  for (const id of disposed) assert.equal(ts.tiles[id].state, TileState.UNLOADED);
  assert.equal(ts.cache.size, loaded.length);
});

test('queued tiles that leave the view are dropped from the queue', async () => {
  const json = synthetic(12);
  const ts = createTileset(json, 'http://localhost/t/tileset.json', {
    fetch: () => new Promise(() => {}), // never answers
    maxConcurrent: 1,
  }).value;
  ts.update(view([0, 0, 500], [0, 1, 0], { fovDeg: 120 }));
  assert.equal(ts.queue.length, 11);
  ts.update(view([0, -300, 200], [0, -600, 200])); // looking away
  assert.equal(ts.queue.length, 0);
  assert.equal(ts.tiles.filter((t) => t.state === TileState.QUEUED).length, 0);
});

test('a throwing parser becomes a FAILED tile, not an exception', async () => {
  const ts = createTileset(synthetic(2), 'http://localhost/t/tileset.json', {
    fetch: async () => ({ ok: true, status: 200, arrayBuffer: async () => new ArrayBuffer(1) }),
    parseContent: async () => { throw new Error('boom'); },
  }).value;
  const s = await settle(ts, view([0, 0, 500], [0, 1, 0], { fovDeg: 120 }));
  assert.equal(s.failed, 2);
  assert.match(s.selected[0].error, /boom/);
});

// A root (no content, geometricError 30) with n leaves on a row, 200 m apart.
function synthetic(n) {
  const children = [];
  for (let i = 0; i < n; i++) {
    const x = (i - (n - 1) / 2) * 200;
    children.push({
      boundingVolume: { box: [0, 0, 10, 90, 0, 0, 0, 90, 0, 0, 0, 10] },
      geometricError: 0,
      transform: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, x, 300, 0, 1],
      content: { uri: `tiles/1/${i}/0.glb` },
    });
  }
  return {
    asset: { version: '1.1' },
    geometricError: 1000,
    root: { refine: 'ADD', geometricError: 1000, boundingVolume: { box: [0, 300, 10, n * 100, 0, 0, 0, 100, 0, 0, 0, 10] }, children },
  };
}

test('mutated tileset.json files never throw', () => {
  const base = readJson('good');
  let seed = 7;
  const rand = () => ((seed = (seed * 1103515245 + 12345) & 0x7fffffff) / 0x7fffffff);
  const junk = [null, -1, 'x', [], {}, NaN, 1e308, [1, 2, 3], true];
  let failures = 0;
  for (let i = 0; i < 300; i++) {
    const json = structuredClone(base);
    // Replace a random value somewhere in the tree with junk.
    const nodes = [];
    const walk = (o) => { for (const k of Object.keys(o)) { nodes.push([o, k]); if (o[k] && typeof o[k] === 'object') walk(o[k]); } };
    walk(json);
    const [o, k] = nodes[Math.floor(rand() * nodes.length)];
    o[k] = junk[Math.floor(rand() * junk.length)];
    let r;
    assert.doesNotThrow(() => { r = createTileset(json, tilesetUrl('good')); });
    assert.equal(typeof r.ok, 'boolean');
    if (!r.ok) { failures += 1; assert.match(r.error, /^tileset /); continue; }
    assert.doesNotThrow(() => r.value.update(view([0, -300, 200], [0, 0, 0])));
  }
  assert.ok(failures > 50, `${failures} mutations detected`);
});

test('REPLACE while streaming: the parent is drawn until every child is loaded, never with them', async () => {
  // tests/data/selection/replace_levels: root r.glb over c0..c3 (error 40, then 8).
  const file = path.join(here, '..', 'data', 'selection', 'replace_levels', 'tileset.json');
  const json = JSON.parse(readFileSync(file, 'utf8'));
  const gates = new Map(); // uri → release()
  const fetch = (url) => new Promise((resolve) => {
    gates.set(path.basename(new URL(url).pathname), () => resolve({ ok: true, status: 200, arrayBuffer: async () => new ArrayBuffer(8) }));
  });
  const ts = createTileset(json, pathToFileURL(file).href, { fetch, maxConcurrent: 8 }).value;
  const v = view([0, 0, 500], [0, 0.001, 0], { height: 512, width: 512, fovDeg: 90 });
  const uris = (list) => list.map((t) => t.contentUri);
  const tick = () => new Promise((r) => setTimeout(r, 1));
  let s = ts.update(v);
  assert.deepEqual(uris(s.requested), ['r.glb', 'c0.glb', 'c1.glb', 'c2.glb', 'c3.glb']);
  assert.equal(s.idle, false);
  gates.get('r.glb')();
  await tick();
  for (const c of ['c0.glb', 'c1.glb', 'c2.glb']) {
    gates.get(c)();
    await tick();
    s = ts.update(v);
    assert.deepEqual(uris(ts.drawable()), ['r.glb'], `after ${c}`);
  }
  gates.get('c3.glb')();
  await tick();
  s = ts.update(v);
  assert.deepEqual(uris(ts.drawable()), ['c0.glb', 'c1.glb', 'c2.glb', 'c3.glb']);
  assert.equal(s.idle, true);
});
