// Pure parts of client/src/ui/panel.js: light direction ↔ azimuth/elevation and
// the 2/3-tone switch.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { lightToAngles, anglesToLight, setToneCount } from '../../client/src/ui/panel.js';

const style = JSON.parse(readFileSync(new URL('../../config/styles/default.json', import.meta.url)));

test('light azimuth (clockwise from north) and elevation round-trip', () => {
  const east = lightToAngles([1, 0, 0]);
  assert.ok(Math.abs(east.azimuth - 90) < 1e-9 && Math.abs(east.elevation) < 1e-9);
  const north = lightToAngles([0, 1, 1]);
  assert.ok(Math.abs(north.azimuth) < 1e-9 && Math.abs(north.elevation - 45) < 1e-9);
  for (const [az, el] of [[0, 30], [135, 60], [300, 10], [359, 89]]) {
    const a = lightToAngles(anglesToLight(az, el));
    assert.ok(Math.abs(a.azimuth - az) < 1e-9 && Math.abs(a.elevation - el) < 1e-9, JSON.stringify(a));
  }
  const d = style.light.direction;
  const back = anglesToLight(lightToAngles(d).azimuth, lightToAngles(d).elevation);
  const n = Math.hypot(...d);
  for (let i = 0; i < 3; i++) assert.ok(Math.abs(back[i] - d[i] / n) < 1e-12);
});

test('tone count 3 → 2 → 3 keeps the end colours and valid thresholds', () => {
  const s3 = style.tones.colors.length === 3 ? style : setToneCount(style, 3);
  const s2 = setToneCount(s3, 2);
  assert.equal(s2.tones.colors.length, 2);
  assert.equal(s2.tones.thresholds.length, 1);
  assert.deepEqual(s2.tones.colors[0], s3.tones.colors[0]);
  assert.deepEqual(s2.tones.colors[1], s3.tones.colors[2]);
  const again = setToneCount(s2, 3);
  assert.equal(again.tones.colors.length, 3);
  assert.equal(again.tones.thresholds.length, 2);
  assert.ok(again.tones.thresholds[0] < again.tones.thresholds[1]);
  for (const t of [...s2.tones.thresholds, ...again.tones.thresholds]) assert.ok(t >= 0 && t <= 1);
  assert.notEqual(s2, s3, 'a copy, the input is untouched');
  assert.equal(s3.tones.colors.length, 3);
});

test('sun date/time → light direction (SPA; Helsinki midsummer noon is high in the south)', async () => {
  const { sunLight } = await import('../../client/src/ui/panel.js');
  // local solar noon in Helsinki (24.94 E) is about 10:20 UT
  const s = sunLight(24.94, 60.17, '2026-06-21', 10 * 60 + 20);
  assert.ok(Math.abs(s.elevation - (90 - 60.17 + 23.44)) < 0.3, `elevation ${s.elevation}`);
  assert.ok(Math.abs(s.azimuth - 180) < 3, `azimuth ${s.azimuth}`);
  const a = lightToAngles(s.direction);
  assert.ok(Math.abs(a.elevation - s.elevation) < 1e-9);
  // midnight in December: below the horizon → clamped to 0.5°
  const n = sunLight(24.94, 60.17, '2026-12-21', 0);
  assert.ok(n.elevation < 0);
  assert.ok(Math.abs(lightToAngles(n.direction).elevation - 0.5) < 1e-9);
});

test('time= rule: the sun over the place at that instant, null below the horizon', async () => {
  const { sunLightAt, instantOf } = await import('../../client/src/ui/panel.js');
  const { parseDateTime } = await import('../../client/src/core/sun.js');
  const t = parseDateTime('2026-06-21T20:15+03:00');
  assert.equal(instantOf(t).toISOString(), '2026-06-21T17:15:00.000Z');
  const s = sunLightAt(t, { lon: 24.9443, lat: 60.1626 });
  // a midsummer evening in Helsinki: low in the west-north-west
  assert.ok(s.elevation > 5 && s.elevation < 20, `elevation ${s.elevation}`);
  assert.ok(s.azimuth > 280 && s.azimuth < 310, `azimuth ${s.azimuth}`);
  assert.ok(Math.abs(lightToAngles(s.direction).elevation - s.elevation) < 1e-9);
  assert.equal(sunLightAt(parseDateTime('2026-12-21T00:00Z'), { lon: 24.94, lat: 60.17 }), null);
});
