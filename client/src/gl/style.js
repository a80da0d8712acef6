// Style validation against the one style schema (client/src/style/style.schema.json),
// as server/src/render/style.cpp.in does with valijson; both run
// tests/server/render_style_cases.json. Returns the broken rule as
// ["style.<path>: <reason>"], or the feature style's malformed expressions
// ('style "<name>": features.<path>: col N: …'); [] when valid.
import STYLE_SCHEMA from '../style/style.schema.json' with { type: 'json' };
import { schemaFailure } from '../core/json_schema.js';
import { compileFeatureStyle } from '../style/feature_style.js';

export { STYLE_SCHEMA };

// JSON pointer → the style path the errors name: /tones/thresholds/1 → tones.thresholds[1].
export function stylePath(pointer) {
  return pointer.split('/').slice(1).map((p) => p.replace(/~1/g, '/').replace(/~0/g, '~'))
    .reduce((out, p) => (/^\d+$/.test(p) ? `${out}[${p}]` : out ? `${out}.${p}` : p), '');
}

// The rules JSON Schema cannot say (the schema's description names them): increasing
// thresholds, every end greater than its start, a light direction that is not zero.
function relations(s) {
  const th = s.tones.thresholds;
  for (let i = 1; i < th.length; i++) if (th[i] <= th[i - 1]) return [`style.tones.thresholds[${i}]: thresholds must increase`];
  for (const [o, a, b] of [['edges', 'fade_start', 'fade_end'], ['fog', 'start', 'end'], ['strokes', 'fade_start', 'fade_end']]) {
    if (s[o][b] <= s[o][a]) return [`style.${o}.${b}: must be greater than ${o}.${a}`];
  }
  const d = s.light.direction;
  if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < 1e-12) return ['style.light.direction: must not be the zero vector'];
  const f = facadeSettings(s);
  if (f.bandPx >= f.windowPx) return ['style.facades.band_px: must be less than facades.window_px'];
  return [];
}

// The façade level-of-detail settings of a style (docs/styling.md "Façades"): its
// facades fields over the schema's defaults, the one source server/src/render/style.cpp.in reads too.
export function facadeSettings(s) {
  const f = (s && s.facades) || {};
  const d = STYLE_SCHEMA.properties.facades.properties;
  const get = (k) => f[k] ?? d[k].default;
  return { windowPx: get('window_px'), bandPx: get('band_px'), hysteresis: get('hysteresis') };
}

export function validateStyle(s) {
  const failure = schemaFailure(STYLE_SCHEMA, s);
  if (failure) {
    const at = failure.indexOf(': ');
    const path = stylePath(failure.slice(0, at));
    return [`style${path ? `.${path}` : ''}: ${failure.slice(at + 2)}`];
  }
  const broken = relations(s);
  if (broken.length || !s.features) return broken;
  // the feature style's expressions (docs/styling.md): every malformed one, with its column
  const c = compileFeatureStyle(s.features, s.name ?? '');
  return c.ok ? [] : c.errors;
}
