// client/src/core/params.js against the shared case file tests/data/params/cases.json
// (docs/server.md "Parameters"); tests/server/params_cases.test.cpp runs the same
// cases through the thumbnail's parser.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { parseViewerParams } from '../../client/src/core/params.js';

const { cases } = JSON.parse(readFileSync(fileURLToPath(new URL('../data/params/cases.json', import.meta.url)), 'utf8'));

// The viewer's result in the case file's terms.
function canonical(v) {
  const { camera } = v;
  return {
    tileset: v.tileset,
    style: v.style,
    camera: camera && { lon: camera.lon, lat: camera.lat, height: camera.height, heading: camera.heading, pitch: camera.pitch },
    bbox: null,
    fov: v.fov,
    time: v.time,
    size: v.width === null ? null : [v.width, v.height],
    maxSse: v.maxSse,
  };
}

// What a case expects of one use: {error} or {expect}.
function expectation(c, use) {
  const o = c[use] ?? {};
  if (o.error !== undefined) return { error: o.error };
  if (c.error !== undefined && Object.keys(o).length === 0) return { error: c.error };
  return { expect: { ...(c.expect ?? {}), ...o } };
}

test('the shared cases: the viewer parses each query as the case file says', () => {
  assert.ok(cases.length > 50);
  for (const c of cases) {
    const want = expectation(c, 'viewer');
    const r = parseViewerParams(`?${new URLSearchParams(c.params)}`);
    if (want.error !== undefined) {
      assert.equal(r.ok, false, `${c.name}: accepted`);
      assert.equal(r.error, want.error, c.name);
      continue;
    }
    assert.ok(r.ok, `${c.name}: ${r.error}`);
    const got = canonical(r.value);
    for (const [k, v] of Object.entries(want.expect)) assert.deepEqual(got[k], v, `${c.name}: ${k}`);
  }
});

test('the camera carries the fov the viewer frames with', () => {
  const r = parseViewerParams('?tileset=h&lon=24.94&lat=60.17&height=800&fov=40');
  assert.deepEqual(r.value.camera, { lon: 24.94, lat: 60.17, height: 800, heading: 0, pitch: -45, fov: 40 });
  assert.equal(r.value.fov, 40);
});

test('a query string with or without its "?" is the same', () => {
  assert.deepEqual(parseViewerParams('tileset=h&w=3&h=4'), parseViewerParams('?tileset=h&w=3&h=4'));
  assert.deepEqual(parseViewerParams('').value, parseViewerParams('?').value);
});
