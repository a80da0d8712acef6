// client/src/core/sun.js against the worked example of Reda & Andreas (NREL/TP-560-34302)
// and against its C++ twin (tiler/src/geo/sun.cpp via build/tiler/merian-sun) on a
// seeded spread of dates and places: both must agree to 1e-6°.
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { buildDir } from '../support/paths.mjs';
import { sunPosition, julianDay, parseDateTime, sunDirectionEnu } from '../../client/src/core/sun.js';

const golden = { lat: 39.742476, lon: -105.1786, elevation: 1830.14, pressure: 820, temperature: 11, deltaT: 67 };

test('worked example: intermediates and zenith/azimuth', () => {
  const s = sunPosition(parseDateTime('2003-10-17T12:30:30-07:00'), golden);
  const near = (a, b, tol, what) => assert.ok(Math.abs(a - b) <= tol, `${what}: ${a} vs ${b}`);
  near(s.jd, 2452930.312847, 1e-6, 'JD');
  near(s.L, 24.0182616917, 1e-8, 'L');
  near(s.B, -0.0001011219, 1e-9, 'B');
  near(s.R, 0.9965422974, 1e-9, 'R');
  near(s.dpsi, -0.0039984, 1e-8, 'Δψ');
  near(s.deps, 0.00166657, 1e-8, 'Δε');
  near(s.epsilon, 23.440465, 1e-6, 'ε');
  near(s.alpha, 202.22741, 1e-5, 'α');
  near(s.delta, -9.31434, 1e-5, 'δ');
  near(s.zenith, 50.11162, 1e-5, 'zenith');
  near(s.azimuth, 194.34024, 1e-5, 'azimuth');
});

test('julian day examples (report table 4)', () => {
  assert.equal(julianDay(2000, 1, 1.5), 2451545);
  assert.equal(julianDay(1987, 6, 19.5), 2446966);
  assert.equal(julianDay(1600, 12, 31), 2305812.5);
  assert.equal(julianDay(-1000, 7, 12.5), 1356001);
});

test('parseDateTime and direction', () => {
  assert.equal(parseDateTime('nonsense'), null);
  assert.equal(parseDateTime('2026-02-30T25:00'), null);
  assert.equal(parseDateTime('2026-06-21T09:15:00+05:30').timezone, 5.5);
  const d = sunDirectionEnu(90, 0);
  assert.ok(Math.abs(d[0] - 1) < 1e-12 && Math.abs(d[2]) < 1e-12);
});

// Deterministic pseudo-random cases (LCG), spread over years, latitudes and hours.
function cases(n) {
  let x = 12345;
  const r = () => ((x = (x * 1103515245 + 12345) % 2147483648) / 2147483648);
  const out = [];
  for (let i = 0; i < n; ++i) {
    const year = 1950 + Math.floor(r() * 150);
    const pad = (v) => String(v).padStart(2, '0');
    const date = `${year}-${pad(1 + Math.floor(r() * 12))}-${pad(1 + Math.floor(r() * 28))}T` +
      `${pad(Math.floor(r() * 24))}:${pad(Math.floor(r() * 60))}:${pad(Math.floor(r() * 60))}Z`;
    out.push({ date, lat: -85 + r() * 170, lon: -180 + r() * 360, elevation: r() * 3000 });
  }
  return out;
}

const sunBin = path.join(buildDir, 'tiler', 'merian-sun');
test('C++ and JS agree', { skip: !existsSync(sunBin) && `no ${sunBin}` }, () => {
  const cs = cases(200);
  const run = spawnSync(sunBin, { input: JSON.stringify(cs), encoding: 'utf8' });
  assert.equal(run.status, 0, run.stderr);
  const cpp = JSON.parse(run.stdout);
  assert.equal(cpp.length, cs.length);
  let worst = 0;
  cs.forEach((c, i) => {
    const js = sunPosition(parseDateTime(c.date), c);
    for (const k of ['zenith', 'azimuth', 'alpha', 'delta']) {
      let d = Math.abs(js[k] - cpp[i][k]);
      if (k === 'azimuth' || k === 'alpha') d = Math.min(d, 360 - d);
      // azimuth is undefined at the zenith/nadir; the cases never get that close
      worst = Math.max(worst, d);
      assert.ok(d < 1e-6, `${c.date} ${c.lat} ${c.lon}: ${k} js ${js[k]} c++ ${cpp[i][k]}`);
    }
  });
  assert.ok(worst < 1e-6);
});

test('merian-sun rejects bad input', { skip: !existsSync(sunBin) && `no ${sunBin}` }, () => {
  const run = spawnSync(sunBin, { input: '[{"date":"soon","lat":0,"lon":0}]', encoding: 'utf8' });
  assert.equal(run.status, 101);
  assert.match(run.stderr, /case 0/);
});
