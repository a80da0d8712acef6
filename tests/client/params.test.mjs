import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parseViewerParams } from '../../client/src/core/params.js';

test('full camera and fixed size', () => {
  const r = parseViewerParams('?tileset=helsinki&lon=24.94&lat=60.17&height=800&heading=30&pitch=-50&fov=40&style=two-tone&w=640&h=480');
  assert.ok(r.ok, r.error);
  assert.deepEqual(r.value.camera, { lon: 24.94, lat: 60.17, height: 800, heading: 30, pitch: -50, fov: 40 });
  assert.equal(r.value.style, 'two-tone');
  assert.equal(r.value.width, 640);
  assert.equal(r.value.height, 480);
});

test('defaults and partial cameras', () => {
  const r = parseViewerParams('');
  assert.equal(r.value.tileset, 'helsinki');
  assert.equal(r.value.camera, null);
  assert.equal(r.value.width, null);
  const p = parseViewerParams('?lon=24&lat=60');
  assert.equal(p.value.camera, null);
  assert.equal(p.warnings.length, 1);
  assert.equal(parseViewerParams('?lon=24&lat=60&height=100').value.camera.pitch, -45);
});

test('bad values are errors naming the parameter', () => {
  assert.match(parseViewerParams('?lon=abc').error, /lon=abc/);
  assert.match(parseViewerParams('?lat=95').error, /lat=95/);
  assert.match(parseViewerParams('?tileset=../etc').error, /tileset/);
  assert.match(parseViewerParams('?w=0&h=10').error, /w=0/);
});

test('time= as the thumbnail takes it; malformed is an error naming it', () => {
  const r = parseViewerParams('?time=2026-06-21T20:15%2B03:00');
  assert.ok(r.ok, r.error);
  assert.deepEqual(r.value.time, { year: 2026, month: 6, day: 21, hour: 20, minute: 15, second: 0, timezone: 3 });
  assert.equal(parseViewerParams('?time=2026-06-21T17:15Z').value.time.timezone, 0);
  assert.equal(parseViewerParams('').value.time, null);
  assert.match(parseViewerParams('?time=21.6.2026').error, /time=21\.6\.2026/);
  assert.match(parseViewerParams('?time=2026-13-01T10:00').error, /time=/);
});

import { geodeticToEcefDeg, ecefToGeodeticDeg } from '../../client/src/core/geodesy.js';

test('geodetic ↔ ECEF round trip (WGS84)', () => {
  for (const [lon, lat, h] of [[24.94, 60.17, 800], [4.3, 52.07, 12.5], [-70, -33, 3000], [0, 0, 0], [179.9, 89.5, 100]]) {
    const g = ecefToGeodeticDeg(geodeticToEcefDeg(lon, lat, h));
    assert.ok(Math.abs(g.lon - lon) < 1e-9 && Math.abs(g.lat - lat) < 1e-9 && Math.abs(g.height - h) < 1e-4, JSON.stringify(g));
  }
  // Equator, prime meridian: x = semi-major axis.
  assert.ok(Math.abs(geodeticToEcefDeg(0, 0, 0)[0] - 6378137) < 1e-6);
});
