// Style validation: the rules of config/styles/README.md, identical to
// server/src/render/style.cpp (both run tests/server/render_style_cases.json).
// Returns every broken rule as "style.<path>: <reason>"; [] when valid.

const isObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);
const isNumber = (v) => typeof v === 'number' && Number.isFinite(v);
const fmt = (x) => (x === Infinity ? 'inf' : x === -Infinity ? '-inf' : String(+x.toFixed(6)));

export function validateStyle(s) {
  const errors = [];
  const fail = (path, why) => errors.push(`style.${path}: ${why}`);
  const join = (path, key) => (path ? `${path}.${key}` : key);
  const object = (v, path, required, optional = []) => {
    if (!isObject(v)) { fail(path, 'expected an object'); return false; }
    for (const k of required) if (!(k in v)) fail(join(path, k), 'missing');
    for (const k of Object.keys(v)) if (!required.includes(k) && !optional.includes(k)) fail(join(path, k), 'unknown key');
    return true;
  };
  const number = (v, path, lo, hi, loOpen = false) => {
    if (!isNumber(v)) { fail(path, 'expected a number'); return false; }
    if (v < lo || v > hi || (loOpen && v === lo)) {
      fail(path, `must be in ${loOpen ? '(' : '['}${fmt(lo)}, ${fmt(hi)}], got ${fmt(v)}`);
      return false;
    }
    return true;
  };
  const color = (v, path) => {
    if (!Array.isArray(v) || v.length !== 3) { fail(path, 'expected a colour [r, g, b]'); return; }
    v.forEach((x, i) => number(x, `${path}[${i}]`, 0, 1));
  };
  const colors = (v, path, lo, hi) => {
    if (!Array.isArray(v) || v.length < lo || v.length > hi) { fail(path, `expected ${lo} to ${hi} colours`); return; }
    v.forEach((c, i) => color(c, `${path}[${i}]`));
  };

  if (!object(s, '', ['tones', 'base_colors', 'edges', 'light', 'background', 'fog'], ['name', 'description', 'max_sse'])) {
    return ['style: expected a JSON object'];
  }
  if ('name' in s && typeof s.name !== 'string') fail('name', 'expected a string');
  if ('description' in s && typeof s.description !== 'string') fail('description', 'expected a string');
  if ('max_sse' in s) number(s.max_sse, 'max_sse', 0, Infinity, true);

  if ('tones' in s && object(s.tones, 'tones', ['thresholds', 'colors'])) {
    const t = s.tones;
    if ('colors' in t) colors(t.colors, 'tones.colors', 2, 3);
    if ('colors' in t && 'thresholds' in t && Array.isArray(t.colors)) {
      const want = t.colors.length - 1;
      const th = t.thresholds;
      if (!Array.isArray(th) || th.length !== want) {
        fail('tones.thresholds', `expected ${want} numbers for ${want + 1} tones`);
      } else {
        th.forEach((x, i) => {
          const p = `tones.thresholds[${i}]`;
          if (number(x, p, -1, 1) && i > 0 && isNumber(th[i - 1]) && x <= th[i - 1]) fail(p, 'thresholds must increase');
        });
      }
    }
  }
  if ('base_colors' in s) colors(s.base_colors, 'base_colors', 1, 8);

  if ('edges' in s && object(s.edges, 'edges', ['color', 'strength', 'normal_threshold', 'depth_threshold', 'fade_start', 'fade_end'])) {
    const e = s.edges;
    if ('color' in e) color(e.color, 'edges.color');
    if ('strength' in e) number(e.strength, 'edges.strength', 0, 1);
    if ('normal_threshold' in e) number(e.normal_threshold, 'edges.normal_threshold', 0, 2);
    if ('depth_threshold' in e) number(e.depth_threshold, 'edges.depth_threshold', 0, Infinity, true);
    const a = 'fade_start' in e && number(e.fade_start, 'edges.fade_start', 0, Infinity);
    const b = 'fade_end' in e && number(e.fade_end, 'edges.fade_end', 0, Infinity);
    if (a && b && e.fade_end <= e.fade_start) fail('edges.fade_end', 'must be greater than edges.fade_start');
  }

  if ('light' in s && object(s.light, 'light', ['direction']) && 'direction' in s.light) {
    const d = s.light.direction;
    if (!Array.isArray(d) || d.length !== 3 || !d.every(isNumber)) fail('light.direction', 'expected 3 numbers [east, north, up]');
    else if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < 1e-12) fail('light.direction', 'must not be the zero vector');
  }

  if ('background' in s && object(s.background, 'background', ['sky', 'ground'])) {
    if ('sky' in s.background) color(s.background.sky, 'background.sky');
    if ('ground' in s.background) color(s.background.ground, 'background.ground');
  }

  if ('fog' in s && object(s.fog, 'fog', ['color', 'start', 'end'])) {
    const f = s.fog;
    if ('color' in f) color(f.color, 'fog.color');
    const a = 'start' in f && number(f.start, 'fog.start', 0, Infinity);
    const b = 'end' in f && number(f.end, 'fog.end', 0, Infinity);
    if (a && b && f.end <= f.start) fail('fog.end', 'must be greater than fog.start');
  }
  return errors;
}
