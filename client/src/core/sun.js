// Solar position after Reda & Andreas, "Solar Position Algorithm for Solar
// Radiation Applications", NREL/TP-560-34302 (2003, rev. 2008), also Solar
// Energy 76 (2004) 577-589: the Earth's heliocentric position from the
// truncated VSOP87 series of its Table A4.2, nutation from Table A4.3,
// aberration, sidereal time, topocentric parallax and refraction (sections
// 3.1-3.15). Stated uncertainty ±0.0003° for years -2000..6000.
// Written from the report; the C++ twin is tiler/src/geo/sun.cpp and
// tests/client/sun.test.mjs checks that both agree.
import { ok, fail } from './result.js';

// Table A4.2: rows of [A, B, C] → A cos(B + C·JME), per power of JME.
const L_TERMS = [
  [[175347046, 0, 0], [3341656, 4.6692568, 6283.07585], [34894, 4.6261, 12566.1517],
    [3497, 2.7441, 5753.3849], [3418, 2.8289, 3.5231], [3136, 3.6277, 77713.7715],
    [2676, 4.4181, 7860.4194], [2343, 6.1352, 3930.2097], [1324, 0.7425, 11506.7698],
    [1273, 2.0371, 529.691], [1199, 1.1096, 1577.3435], [990, 5.233, 5884.927],
    [902, 2.045, 26.298], [857, 3.508, 398.149], [780, 1.179, 5223.694],
    [753, 2.533, 5507.553], [505, 4.583, 18849.228], [492, 4.205, 775.523],
    [357, 2.92, 0.067], [317, 5.849, 11790.629], [284, 1.899, 796.298],
    [271, 0.315, 10977.079], [243, 0.345, 5486.778], [206, 4.806, 2544.314],
    [205, 1.869, 5573.143], [202, 2.458, 6069.777], [156, 0.833, 213.299],
    [132, 3.411, 2942.463], [126, 1.083, 20.775], [115, 0.645, 0.98],
    [103, 0.636, 4694.003], [102, 0.976, 15720.839], [102, 4.267, 7.114],
    [99, 6.21, 2146.17], [98, 0.68, 155.42], [86, 5.98, 161000.69],
    [85, 1.3, 6275.96], [85, 3.67, 71430.7], [80, 1.81, 17260.15],
    [79, 3.04, 12036.46], [75, 1.76, 5088.63], [74, 3.5, 3154.69],
    [74, 4.68, 801.82], [70, 0.83, 9437.76], [62, 3.98, 8827.39],
    [61, 1.82, 7084.9], [57, 2.78, 6286.6], [56, 4.39, 14143.5],
    [56, 3.47, 6279.55], [52, 0.19, 12139.55], [52, 1.33, 1748.02],
    [51, 0.28, 5856.48], [49, 0.49, 1194.45], [41, 5.37, 8429.24],
    [41, 2.4, 19651.05], [39, 6.17, 10447.39], [37, 6.04, 10213.29],
    [37, 2.57, 1059.38], [36, 1.71, 2352.87], [36, 1.78, 6812.77],
    [33, 0.59, 17789.85], [30, 0.44, 83996.85], [30, 2.74, 1349.87],
    [25, 3.16, 4690.48]],
  [[628331966747, 0, 0], [206059, 2.678235, 6283.07585], [4303, 2.6351, 12566.1517],
    [425, 1.59, 3.523], [119, 5.796, 26.298], [109, 2.966, 1577.344],
    [93, 2.59, 18849.23], [72, 1.14, 529.69], [68, 1.87, 398.15],
    [67, 4.41, 5507.55], [59, 2.89, 5223.69], [56, 2.17, 155.42],
    [45, 0.4, 796.3], [36, 0.47, 775.52], [29, 2.65, 7.11],
    [21, 5.34, 0.98], [19, 1.85, 5486.78], [19, 4.97, 213.3],
    [17, 2.99, 6275.96], [16, 0.03, 2544.31], [16, 1.43, 2146.17],
    [15, 1.21, 10977.08], [12, 2.83, 1748.02], [12, 3.26, 5088.63],
    [12, 5.27, 1194.45], [12, 2.08, 4694], [11, 0.77, 553.57],
    [10, 1.3, 6286.6], [10, 4.24, 1349.87], [9, 2.7, 242.73],
    [9, 5.64, 951.72], [8, 5.3, 2352.87], [6, 2.65, 9437.76],
    [6, 4.67, 4690.48]],
  [[52919, 0, 0], [8720, 1.0721, 6283.0758], [309, 0.867, 12566.152],
    [27, 0.05, 3.52], [16, 5.19, 26.3], [16, 3.68, 155.42],
    [10, 0.76, 18849.23], [9, 2.06, 77713.77], [7, 0.83, 775.52],
    [5, 4.66, 1577.34], [4, 1.03, 7.11], [4, 3.44, 5573.14],
    [3, 5.14, 796.3], [3, 6.05, 5507.55], [3, 1.19, 242.73],
    [3, 6.12, 529.69], [3, 0.31, 398.15], [3, 2.28, 553.57],
    [2, 4.38, 5223.69], [2, 3.75, 0.98]],
  [[289, 5.844, 6283.076], [35, 0, 0], [17, 5.49, 12566.15],
    [3, 5.2, 155.42], [1, 4.72, 3.52], [1, 5.3, 18849.23],
    [1, 5.97, 242.73]],
  [[114, 3.142, 0], [8, 4.13, 6283.08], [1, 3.84, 12566.15]],
  [[1, 3.14, 0]],
];

const B_TERMS = [
  [[280, 3.199, 84334.662], [102, 5.422, 5507.553], [80, 3.88, 5223.69],
    [44, 3.7, 2352.87], [32, 4, 1577.34]],
  [[9, 3.9, 5507.55], [6, 1.73, 5223.69]],
];

const R_TERMS = [
  [[100013989, 0, 0], [1670700, 3.0984635, 6283.07585], [13956, 3.05525, 12566.1517],
    [3084, 5.1985, 77713.7715], [1628, 1.1739, 5753.3849], [1576, 2.8469, 7860.4194],
    [925, 5.453, 11506.77], [542, 4.564, 3930.21], [472, 3.661, 5884.927],
    [346, 0.964, 5507.553], [329, 5.9, 5223.694], [307, 0.299, 5573.143],
    [243, 4.273, 11790.629], [212, 5.847, 1577.344], [186, 5.022, 10977.079],
    [175, 3.012, 18849.228], [110, 5.055, 5486.778], [98, 0.89, 6069.78],
    [86, 5.69, 15720.84], [86, 1.27, 161000.69], [65, 0.27, 17260.15],
    [63, 0.92, 529.69], [57, 2.01, 83996.85], [56, 5.24, 71430.7],
    [49, 3.25, 2544.31], [47, 2.58, 775.52], [45, 5.54, 9437.76],
    [43, 6.01, 6275.96], [39, 5.36, 4694], [38, 2.39, 8827.39],
    [37, 0.83, 19651.05], [37, 4.9, 12139.55], [36, 1.67, 12036.46],
    [35, 1.84, 2942.46], [33, 0.24, 7084.9], [32, 0.18, 5088.63],
    [32, 1.78, 398.15], [28, 1.21, 6286.6], [28, 1.9, 6279.55],
    [26, 4.59, 10447.39]],
  [[103019, 1.10749, 6283.07585], [1721, 1.0644, 12566.1517], [702, 3.142, 0],
    [32, 1.02, 18849.23], [31, 2.84, 5507.55], [25, 1.32, 5223.69],
    [18, 1.42, 1577.34], [10, 5.91, 10977.08], [9, 1.42, 6275.96],
    [9, 0.27, 5486.78]],
  [[4359, 5.7846, 6283.0758], [124, 5.579, 12566.152], [12, 3.14, 0],
    [9, 3.63, 77713.77], [6, 1.87, 5573.14], [3, 5.47, 18849.23]],
  [[145, 4.273, 6283.076], [7, 3.92, 12566.15]],
  [[4, 2.56, 6283.08]],
];

// Table A4.3: [Y0..Y4, a, b, c, d] — Δψ += (a + b·JCE) sin(ΣXᵢYᵢ),
// Δε += (c + d·JCE) cos(ΣXᵢYᵢ), in units of 0.0001″.
const NUTATION = [
  [0, 0, 0, 0, 1, -171996, -174.2, 92025, 8.9], [-2, 0, 0, 2, 2, -13187, -1.6, 5736, -3.1],
  [0, 0, 0, 2, 2, -2274, -0.2, 977, -0.5], [0, 0, 0, 0, 2, 2062, 0.2, -895, 0.5],
  [0, 1, 0, 0, 0, 1426, -3.4, 54, -0.1], [0, 0, 1, 0, 0, 712, 0.1, -7, 0],
  [-2, 1, 0, 2, 2, -517, 1.2, 224, -0.6], [0, 0, 0, 2, 1, -386, -0.4, 200, 0],
  [0, 0, 1, 2, 2, -301, 0, 129, -0.1], [-2, -1, 0, 2, 2, 217, -0.5, -95, 0.3],
  [-2, 0, 1, 0, 0, -158, 0, 0, 0], [-2, 0, 0, 2, 1, 129, 0.1, -70, 0],
  [0, 0, -1, 2, 2, 123, 0, -53, 0], [2, 0, 0, 0, 0, 63, 0, 0, 0],
  [0, 0, 1, 0, 1, 63, 0.1, -33, 0], [2, 0, -1, 2, 2, -59, 0, 26, 0],
  [0, 0, -1, 0, 1, -58, -0.1, 32, 0], [0, 0, 1, 2, 1, -51, 0, 27, 0],
  [-2, 0, 2, 0, 0, 48, 0, 0, 0], [0, 0, -2, 2, 1, 46, 0, -24, 0],
  [2, 0, 0, 2, 2, -38, 0, 16, 0], [0, 0, 2, 2, 2, -31, 0, 13, 0],
  [0, 0, 2, 0, 0, 29, 0, 0, 0], [-2, 0, 1, 2, 2, 29, 0, -12, 0],
  [0, 0, 0, 2, 0, 26, 0, 0, 0], [-2, 0, 0, 2, 0, -22, 0, 0, 0],
  [0, 0, -1, 2, 1, 21, 0, -10, 0], [0, 2, 0, 0, 0, 17, -0.1, 0, 0],
  [2, 0, -1, 0, 1, 16, 0, -8, 0], [-2, 2, 0, 2, 2, -16, 0.1, 7, 0],
  [0, 1, 0, 0, 1, -15, 0, 9, 0], [-2, 0, 1, 0, 1, -13, 0, 7, 0],
  [0, -1, 0, 0, 1, -12, 0, 6, 0], [0, 0, 2, -2, 0, 11, 0, 0, 0],
  [2, 0, -1, 2, 1, -10, 0, 5, 0], [2, 0, 1, 2, 2, -8, 0, 3, 0],
  [0, 1, 0, 2, 2, 7, 0, -3, 0], [-2, 1, 1, 0, 0, -7, 0, 0, 0],
  [0, -1, 0, 2, 2, -7, 0, 3, 0], [2, 0, 0, 2, 1, -7, 0, 3, 0],
  [2, 0, 1, 0, 0, 6, 0, 0, 0], [-2, 0, 2, 2, 2, 6, 0, -3, 0],
  [-2, 0, 1, 2, 1, 6, 0, -3, 0], [2, 0, -2, 0, 1, -6, 0, 3, 0],
  [2, 0, 0, 0, 1, -6, 0, 3, 0], [0, -1, 1, 0, 0, 5, 0, 0, 0],
  [-2, -1, 0, 2, 1, -5, 0, 3, 0], [-2, 0, 0, 0, 1, -5, 0, 3, 0],
  [0, 0, 2, 2, 1, -5, 0, 3, 0], [-2, 0, 2, 0, 1, 4, 0, 0, 0],
  [-2, 1, 0, 2, 1, 4, 0, 0, 0], [0, 0, 1, -2, 0, 4, 0, 0, 0],
  [-1, 0, 1, 0, 0, -4, 0, 0, 0], [-2, 1, 0, 0, 0, -4, 0, 0, 0],
  [1, 0, 0, 0, 0, -4, 0, 0, 0], [0, 0, 1, 2, 0, 3, 0, 0, 0],
  [0, 0, -2, 2, 2, -3, 0, 0, 0], [-1, -1, 1, 0, 0, -3, 0, 0, 0],
  [0, 1, 1, 0, 0, -3, 0, 0, 0], [0, -1, 1, 2, 2, -3, 0, 0, 0],
  [2, -1, -1, 2, 2, -3, 0, 0, 0], [0, 0, 3, 2, 2, -3, 0, 0, 0],
  [2, -1, 0, 2, 2, -3, 0, 0, 0],
];

const RAD = Math.PI / 180;
const DEG = 180 / Math.PI;
const limit360 = (d) => { const r = d % 360; return r < 0 ? r + 360 : r; };

// Section 3.1.1: Julian day of a UT calendar instant (Gregorian after
// 1582-10-15, Julian before). `day` may carry the fraction of the day.
export function julianDay(year, month, day) {
  let y = year, m = month;
  if (m <= 2) { y -= 1; m += 12; }
  let jd = Math.trunc(365.25 * (y + 4716)) + Math.trunc(30.6001 * (m + 1)) + day - 1524.5;
  if (jd > 2299160) { const a = Math.trunc(y / 100); jd += 2 - a + Math.trunc(a / 4); }
  return jd;
}

// ΔT = TT − UT in seconds when none is given: Espenak & Meeus' polynomials
// (NASA eclipse web site, 2006) for 1986-2150. An error of a minute moves the
// sun by less than 0.001°, so this is far inside the 0.01° budget.
export function estimateDeltaT(year) {
  if (year < 1986) return 57;
  if (year < 2005) {
    const t = year - 2000;
    return 63.86 + 0.3345 * t - 0.060374 * t ** 2 + 0.0017275 * t ** 3 + 0.000651814 * t ** 4 + 0.00002373599 * t ** 5;
  }
  if (year < 2050) { const t = year - 2000; return 62.92 + 0.32217 * t + 0.005589 * t * t; }
  const u = (year - 1820) / 100;
  return -20 + 32 * u * u - 0.5628 * (2150 - year);
}

function series(terms, jme) {
  let sum = 0, p = 1;
  for (const rows of terms) {
    let s = 0;
    for (const [a, b, c] of rows) s += a * Math.cos(b + c * jme);
    sum += s * p;
    p *= jme;
  }
  return sum / 1e8;
}

/**
 * Sun position for a UT instant and a place.
 * @param {object} t   {year, month, day, hour, minute, second, timezone} — local clock time and
 *                     its offset from UT in hours (timezone -7 for UT-7), or {jd} (UT)
 * @param {object} p   {lat, lon, elevation=0, pressure=1013.25 mbar, temperature=15 °C, deltaT}
 * @returns {{zenith, azimuth, elevation, ...}} degrees; azimuth clockwise from north;
 *          zenith/elevation topocentric with refraction; the intermediates of the report
 *          (jd, L, B, R, theta, beta, dpsi, deps, epsilon, lambda, nu, alpha, delta, H, ...).
 */
export function sunPosition(t, p) {
  const jd = t.jd ?? julianDay(t.year, t.month,
    t.day + ((t.hour ?? 0) - (t.timezone ?? 0) + (t.minute ?? 0) / 60 + (t.second ?? 0) / 3600) / 24);
  const year = t.year != null ? t.year + ((t.month ?? 1) - 0.5) / 12 : 2000 + (jd - 2451545) / 365.25;
  const deltaT = p.deltaT ?? estimateDeltaT(year);
  const jde = jd + deltaT / 86400;
  const jc = (jd - 2451545) / 36525;
  const jce = (jde - 2451545) / 36525;
  const jme = jce / 10;

  // 3.2 heliocentric longitude, latitude, radius
  const L = limit360(series(L_TERMS, jme) * DEG);
  const B = series(B_TERMS, jme) * DEG;
  const R = series(R_TERMS, jme);
  // 3.3 geocentric
  const theta = limit360(L + 180);
  const beta = -B;
  // 3.4 nutation
  const x = [
    297.85036 + 445267.11148 * jce - 0.0019142 * jce ** 2 + jce ** 3 / 189474,
    357.52772 + 35999.05034 * jce - 0.0001603 * jce ** 2 - jce ** 3 / 300000,
    134.96298 + 477198.867398 * jce + 0.0086972 * jce ** 2 + jce ** 3 / 56250,
    93.27191 + 483202.017538 * jce - 0.0036825 * jce ** 2 + jce ** 3 / 327270,
    125.04452 - 1934.136261 * jce + 0.0020708 * jce ** 2 + jce ** 3 / 450000,
  ];
  let dpsi = 0, deps = 0;
  for (const r of NUTATION) {
    const arg = (x[0] * r[0] + x[1] * r[1] + x[2] * r[2] + x[3] * r[3] + x[4] * r[4]) * RAD;
    dpsi += (r[5] + r[6] * jce) * Math.sin(arg);
    deps += (r[7] + r[8] * jce) * Math.cos(arg);
  }
  dpsi /= 36000000;
  deps /= 36000000;
  // 3.5 true obliquity
  const u = jme / 10;
  const eps0 = 84381.448 + u * (-4680.93 + u * (-1.55 + u * (1999.25 + u * (-51.38 + u * (-249.67
    + u * (-39.05 + u * (7.12 + u * (27.87 + u * (5.79 + u * 2.45)))))))));
  const epsilon = eps0 / 3600 + deps;
  // 3.6-3.7 aberration, apparent longitude
  const dtau = -20.4898 / (3600 * R);
  const lambda = theta + dpsi + dtau;
  // 3.8 apparent sidereal time at Greenwich
  const nu0 = limit360(280.46061837 + 360.98564736629 * (jd - 2451545) + 0.000387933 * jc * jc - jc ** 3 / 38710000);
  const nu = nu0 + dpsi * Math.cos(epsilon * RAD);
  // 3.9-3.10 geocentric right ascension and declination
  const lr = lambda * RAD, er = epsilon * RAD, br = beta * RAD;
  const alpha = limit360(Math.atan2(Math.sin(lr) * Math.cos(er) - Math.tan(br) * Math.sin(er), Math.cos(lr)) * DEG);
  const delta = Math.asin(Math.sin(br) * Math.cos(er) + Math.cos(br) * Math.sin(er) * Math.sin(lr)) * DEG;
  // 3.11 local hour angle
  const H = limit360(nu + p.lon - alpha);
  // 3.12 topocentric (parallax)
  const xi = 8.794 / (3600 * R) * RAD;
  const phi = p.lat * RAD;
  const elev = p.elevation ?? 0;
  const uu = Math.atan(0.99664719 * Math.tan(phi));
  const xx = Math.cos(uu) + elev / 6378140 * Math.cos(phi);
  const yy = 0.99664719 * Math.sin(uu) + elev / 6378140 * Math.sin(phi);
  const Hr = H * RAD, dr = delta * RAD;
  const dalpha = Math.atan2(-xx * Math.sin(xi) * Math.sin(Hr), Math.cos(dr) - xx * Math.sin(xi) * Math.cos(Hr));
  const deltaP = Math.atan2((Math.sin(dr) - yy * Math.sin(xi)) * Math.cos(dalpha),
    Math.cos(dr) - xx * Math.sin(xi) * Math.cos(Hr));
  const Hp = Hr - dalpha;
  // 3.13-3.14 elevation with refraction (applied only above the refraction
  // horizon: the sun's radius plus the refraction at the horizon, 0.8333°)
  const e0 = Math.asin(Math.sin(phi) * Math.sin(deltaP) + Math.cos(phi) * Math.cos(deltaP) * Math.cos(Hp)) * DEG;
  const pressure = p.pressure ?? 1013.25, temperature = p.temperature ?? 15;
  const de = e0 >= -0.8333
    ? (pressure / 1010) * (283 / (273 + temperature)) * 1.02 / (60 * Math.tan((e0 + 10.3 / (e0 + 5.11)) * RAD))
    : 0;
  const elevation = e0 + de;
  // 3.15 azimuth (astronomers' Γ from south, +180 → from north, clockwise)
  const gamma = Math.atan2(Math.sin(Hp), Math.cos(Hp) * Math.sin(phi) - Math.tan(deltaP) * Math.cos(phi)) * DEG;
  const azimuth = limit360(gamma + 180);
  return {
    jd, jde, L, B, R, theta, beta, dpsi, deps, epsilon, lambda, nu, alpha, delta, H,
    alphaPrime: alpha + dalpha * DEG, deltaPrime: deltaP * DEG, Hprime: Hp * DEG,
    e0, de, elevation, zenith: 90 - elevation, azimuth,
  };
}

// Unit vector towards the sun in a local east-north-up frame.
export function sunDirectionEnu(azimuthDeg, elevationDeg) {
  const a = azimuthDeg * RAD, e = elevationDeg * RAD;
  return [Math.sin(a) * Math.cos(e), Math.cos(a) * Math.cos(e), Math.sin(e)];
}

// "YYYY-MM-DDTHH:MM[:SS[.s]][Z|±HH[:]MM]" (ISO 8601, no offset: UTC) → Result of the
// {year, month, day, hour, minute, second, timezone} sunPosition takes; the error is
// phrased to follow a parameter name ("must be …" or "is not a real date and time: …").
// Calendar dates are checked (Gregorian leap years); 24:00:00 is the end of a day;
// offsets lie within ±14:00. docs/server.md "Parameters"; the twin of read_date_time
// in tiler/src/geo/sun.cpp (tests/data/params/cases.json runs both).
export function readDateTime(s) {
  const m = /^\s*(\d{4})-(\d\d)-(\d\d)[T ](\d\d):(\d\d)(?::(\d\d(?:\.\d+)?))?(Z|[+-]\d\d:?\d\d)?\s*$/.exec(String(s));
  if (!m) return fail('must be YYYY-MM-DDTHH:MM[:SS][Z|±HH:MM]');
  const bad = 'is not a real date and time: ';
  const [, y, mo, d, h, mi, sec, tz] = m;
  let timezone = 0;
  let offsetMinutes = 0;
  if (tz && tz !== 'Z') {
    const sign = tz[0] === '-' ? -1 : 1;
    const digits = tz.slice(1).replace(':', '');
    offsetMinutes = Number(digits.slice(2));
    timezone = sign * (Number(digits.slice(0, 2)) + offsetMinutes / 60);
  }
  const t = { year: +y, month: +mo, day: +d, hour: +h, minute: +mi, second: sec ? +sec : 0, timezone };
  if (t.month < 1 || t.month > 12) return fail(`${bad}month ${mo} does not exist`);
  const leap = t.year % 4 === 0 && (t.year % 100 !== 0 || t.year % 400 === 0);
  const monthDays = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31][t.month - 1] + (t.month === 2 && leap ? 1 : 0);
  if (t.day < 1 || t.day > monthDays) return fail(`${bad}day ${d} does not exist in ${y}-${mo}`);
  if (t.hour > 24 || (t.hour === 24 && (t.minute > 0 || t.second > 0))) return fail(`${bad}hour ${h} does not exist (24 only as 24:00:00)`);
  if (t.minute > 59) return fail(`${bad}minute ${mi} does not exist`);
  if (t.second >= 61) return fail(`${bad}second ${sec} does not exist`); // 60: a leap second
  if (offsetMinutes > 59 || Math.abs(timezone) > 14) return fail(`${bad}UTC offset ${tz} does not exist (±14:00 at most)`);
  return ok(t);
}

// readDateTime's value, or null.
export function parseDateTime(s) {
  const r = readDateTime(s);
  return r.ok ? r.value : null;
}
