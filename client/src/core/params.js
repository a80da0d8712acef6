// Viewer URL parameters (docs/team-brief.md "The viewer URL"):
//   ?tileset=<name>&lon=&lat=&height=&heading=&pitch=&fov=&style=<name>&w=&h=&maxSse=&time=
// Returns {ok, value: {tileset, style, camera|null, width|null, height|null, maxSse|null,
// time|null}, warnings}. `time` is the thumbnail's (docs/server.md): the sun at that
// instant lights the view instead of the style's light.
// A camera is given only when lon, lat and height are all present; heading/pitch/fov
// default to 0 / -45 / 45.
import { ok, fail } from './result.js';
import { parseDateTime } from './sun.js';

const NAME_RE = /^[A-Za-z0-9_.-]+$/;

export function parseViewerParams(search) {
  const q = new URLSearchParams(search);
  const warnings = [];
  const num = (key, { min = -Infinity, max = Infinity } = {}) => {
    if (!q.has(key) || q.get(key) === '') return { value: undefined };
    const v = Number(q.get(key));
    if (!Number.isFinite(v)) return { error: `URL parameter ${key}=${q.get(key)} is not a number` };
    if (v < min || v > max) return { error: `URL parameter ${key}=${v} outside [${min}, ${max}]` };
    return { value: v };
  };
  const fields = {
    lon: num('lon', { min: -180, max: 180 }),
    lat: num('lat', { min: -90, max: 90 }),
    height: num('height', { min: -1e4, max: 1e8 }),
    heading: num('heading'),
    pitch: num('pitch', { min: -90, max: 90 }),
    fov: num('fov', { min: 1, max: 170 }),
    w: num('w', { min: 1, max: 8192 }),
    h: num('h', { min: 1, max: 8192 }),
    maxSse: num('maxSse', { min: 0.1, max: 1e4 }),
  };
  for (const f of Object.values(fields)) if (f.error) return fail(f.error);
  const tileset = q.get('tileset') || 'helsinki';
  const style = q.get('style') || 'default';
  if (!NAME_RE.test(tileset)) return fail(`URL parameter tileset=${tileset} is not a plain name`);
  if (!NAME_RE.test(style)) return fail(`URL parameter style=${style} is not a plain name`);
  let time = null;
  if (q.has('time') && q.get('time') !== '') {
    time = parseDateTime(q.get('time'));
    if (!time) return fail(`URL parameter time=${q.get('time')} must be YYYY-MM-DDTHH:MM[:SS][Z|±HH:MM]`);
  }
  const v = Object.fromEntries(Object.entries(fields).map(([k, f]) => [k, f.value]));
  let camera = null;
  const given = ['lon', 'lat', 'height'].filter((k) => v[k] !== undefined);
  if (given.length === 3) {
    camera = { lon: v.lon, lat: v.lat, height: v.height, heading: v.heading ?? 0, pitch: v.pitch ?? -45, fov: v.fov ?? 45 };
  } else if (given.length > 0) {
    warnings.push(`camera needs lon, lat and height; got only ${given.join(', ')} — framing the tileset instead`);
  }
  if ((v.w === undefined) !== (v.h === undefined)) warnings.push('w and h must be given together; ignoring the one given');
  const sized = v.w !== undefined && v.h !== undefined;
  return ok({
    tileset,
    style,
    camera,
    fov: v.fov ?? 45,
    width: sized ? Math.round(v.w) : null,
    height: sized ? Math.round(v.h) : null,
    maxSse: v.maxSse ?? null,
    time,
  }, warnings);
}
