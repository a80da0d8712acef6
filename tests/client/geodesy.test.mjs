// client/src/core/geodesy.js: WGS84 geodetic ↔ ECEF.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { geodeticToEcefDeg, ecefToGeodeticDeg } from '../../client/src/core/geodesy.js';

test('geodetic ↔ ECEF round trip (WGS84)', () => {
  for (const [lon, lat, h] of [[24.94, 60.17, 800], [4.3, 52.07, 12.5], [-70, -33, 3000], [0, 0, 0], [179.9, 89.5, 100]]) {
    const g = ecefToGeodeticDeg(geodeticToEcefDeg(lon, lat, h));
    assert.ok(Math.abs(g.lon - lon) < 1e-9 && Math.abs(g.lat - lat) < 1e-9 && Math.abs(g.height - h) < 1e-4, JSON.stringify(g));
  }
  // Equator, prime meridian: x = semi-major axis.
  assert.ok(Math.abs(geodeticToEcefDeg(0, 0, 0)[0] - 6378137) < 1e-6);
});
