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

  if (!object(s, '', ['tones', 'base_colors', 'edges', 'light', 'background', 'fog', 'strokes'], ['name', 'description', 'max_sse', 'shadows', 'thematic'])) {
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
  if ('strokes' in s && object(s.strokes, 'strokes', ['weight', 'color', 'brightness', 'alpha', 'width', 'count', 'length_jitter',
    'tilt', 'wobble', 'depth_offset', 'creases', 'min_length', 'cull_length', 'fade_start', 'fade_end', 'class_texture', 'class_width'])) {
    const k = s.strokes;
    const num = (key, lo, hi, loOpen = false) => key in k && number(k[key], `strokes.${key}`, lo, hi, loOpen);
    num('weight', 0, 1);
    if ('color' in k) color(k.color, 'strokes.color');
    num('brightness', 0, 4);
    num('alpha', 0, 1);
    num('width', 0, 64, true);
    if (num('count', 1, 3) && !Number.isInteger(k.count)) fail('strokes.count', 'expected an integer');
    num('length_jitter', 0, 100);
    num('tilt', 0, 50);
    num('wobble', 0, 20);
    num('depth_offset', 0, 16);
    num('creases', 0, 1);
    num('min_length', 0, Infinity);
    num('cull_length', 0, Infinity);
    const a = num('fade_start', 0, Infinity), b = num('fade_end', 0, Infinity);
    if (a && b && k.fade_end <= k.fade_start) fail('strokes.fade_end', 'must be greater than strokes.fade_start');
    for (const key of ['class_texture', 'class_width']) {
      if (!(key in k)) continue;
      const v = k[key];
      if (!Array.isArray(v) || v.length !== 8) { fail(`strokes.${key}`, 'expected 8 numbers, one per edge class'); continue; }
      const tex = key === 'class_texture';
      v.forEach((x, i) => {
        if (number(x, `strokes.${key}[${i}]`, 0, tex ? 3 : 4) && tex && !Number.isInteger(x)) fail(`strokes.${key}[${i}]`, 'expected an integer (atlas row)');
      });
    }
  }
  // shadows (optional): volumes 0|1, ground 0 none 1 hard 2 soft 3 hatched
  if ('shadows' in s && object(s.shadows, 'shadows', [], ['volumes', 'ground', 'intensity', 'color', 'softness', 'hatch_spacing', 'hatch_angle'])) {
    const h = s.shadows;
    const integer = (k, hi) => {
      if (k in h && number(h[k], `shadows.${k}`, 0, hi) && !Number.isInteger(h[k])) fail(`shadows.${k}`, 'expected an integer');
    };
    integer('volumes', 1);
    integer('ground', 3);
    if ('intensity' in h) number(h.intensity, 'shadows.intensity', 0, 1);
    if ('color' in h) color(h.color, 'shadows.color');
    if ('softness' in h) number(h.softness, 'shadows.softness', 0, 1);
    if ('hatch_spacing' in h) number(h.hatch_spacing, 'shadows.hatch_spacing', 0, Infinity, true);
    if ('hatch_angle' in h) number(h.hatch_angle, 'shadows.hatch_angle', -360, 360);
  }
  // thematic (optional): weights of data-driven graphics parameters
  if ('thematic' in s && object(s.thematic, 'thematic', [], ['roof_colour'])) {
    if ('roof_colour' in s.thematic) number(s.thematic.roof_colour, 'thematic.roof_colour', 0, 1);
  }
  return errors;
}
