// Viewer URL parameters: the rules of docs/server.md "Parameters", which the
// thumbnail endpoint follows too (server/src/http/thumbnail_params.cpp); both run
// tests/data/params/cases.json. search: location.search (or any query string).
// Returns Result<{tileset|null, style|null, camera|null, fov, width|null, height|null,
// maxSse|null, time|null}>: tileset null → the viewer opens the only served tileset;
// style null → the default style; camera null → the view frames the tileset.
import { ok, fail } from './result.js';
import { readDateTime } from './sun.js';

// In the order the rules check them (the first failing one is reported).
const NUMBERS = [
  ['lon', -180, 180],
  ['lat', -90, 90],
  ['height', -1000, 1e7],
  ['heading', -360, 360],
  ['pitch', -90, 90],
  ['fov', 1, 150],
  ['maxSse', 0.1, 1e4],
];
const CAMERA = ['lon', 'lat', 'height', 'heading', 'pitch'];
const KNOWN = ['tileset', 'style', ...NUMBERS.map((n) => n[0]), 'w', 'h', 'time'];
// The canvas: at least a pixel, at most WebGL2's MAX_TEXTURE_SIZE under SwiftShader.
export const VIEWER_SIZE = { min: 1, max: 8192 };

const NAME_RE = /^[A-Za-z0-9_-][A-Za-z0-9_.-]*$/;
const NUMBER_RE = /^-?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/;
const INTEGER_RE = /^-?\d{1,9}$/;

export function parseViewerParams(search) {
  const pairs = [...new URLSearchParams(search)];
  const err = (why) => fail(why);
  const unknown = pairs.map(([k]) => k).filter((k) => !KNOWN.includes(k)).sort();
  if (unknown.length > 0) {
    const k = unknown[0];
    return err(`unknown parameter '${k}'${k === 'width' ? " (the image size is w and h; height is the camera's)" : ''}`);
  }
  const given = new Map();
  for (const k of KNOWN) {
    const values = pairs.filter(([name]) => name === k).map(([, v]) => v);
    if (values.length > 1) return err(`parameter '${k}' given more than once`);
    if (values.length === 1) given.set(k, values[0]);
  }
  for (const k of KNOWN) if (given.get(k) === '') return err(`parameter '${k}' is empty`);

  for (const k of ['tileset', 'style']) {
    const v = given.get(k);
    if (v !== undefined && !NAME_RE.test(v)) return err(`parameter '${k}' must be a plain name (letters, digits, _ . -), got '${v}'`);
  }
  const num = {};
  for (const [k, lo, hi] of NUMBERS) {
    const v = given.get(k);
    if (v === undefined) continue;
    const x = Number(v);
    if (!NUMBER_RE.test(v) || !Number.isFinite(x)) return err(`parameter '${k}' must be a finite number, got '${v}'`);
    if (x < lo || x > hi) return err(`parameter '${k}' must be in [${lo}, ${hi}], got ${v}`);
    num[k] = x;
  }
  let camera = null;
  if (CAMERA.some((k) => k in num)) {
    for (const k of ['lon', 'lat', 'height']) {
      if (!(k in num)) return err(`parameter '${k}' is required for a camera (lon, lat and height)`);
    }
    camera = { lon: num.lon, lat: num.lat, height: num.height, heading: num.heading ?? 0, pitch: num.pitch ?? -45, fov: num.fov ?? 45 };
  }
  let time = null;
  if (given.has('time')) {
    const t = readDateTime(given.get('time'));
    if (!t.ok) return err(`parameter 'time' ${t.error}, got '${given.get('time')}'`);
    time = t.value;
  }
  const size = {};
  for (const k of ['w', 'h']) {
    const v = given.get(k);
    if (v === undefined) continue;
    if (!INTEGER_RE.test(v)) return err(`parameter '${k}' must be an integer, got '${v}'`);
    const x = Number(v);
    if (x < VIEWER_SIZE.min || x > VIEWER_SIZE.max) return err(`parameter '${k}' must be in [${VIEWER_SIZE.min}, ${VIEWER_SIZE.max}], got ${v}`);
    size[k] = x;
  }
  // The canvas fits the window unless both are given (docs/server.md "Parameters").
  if (('w' in size) !== ('h' in size)) return err('give both w and h, or neither');
  return ok({
    tileset: given.get('tileset') ?? null,
    style: given.get('style') ?? null,
    camera,
    fov: num.fov ?? 45,
    width: size.w ?? null,
    height: size.h ?? null,
    maxSse: num.maxSse ?? null,
    time,
  });
}
