// A style's `features` block: a 3D Tiles style (spec "Styling": defines, show, color,
// meta; conditions) plus merian's NPR properties (config/styles/README.md "Feature
// styles"), compiled once and evaluated per feature from the tile's property table.
// server/src/render/feature_style.cpp is the same in C++ (tests/data/style/cases.json).
import { parseExpression } from './parse.js';
import { evaluate, EvalFailure, fromProperty, typeName } from './evaluate.js';

// Every property a feature style may set, with the type its value must have.
export const FEATURE_PROPERTIES = {
  show: 'boolean',        // spec: false hides the feature
  color: 'vec4',          // spec; merian: rgb replaces the base colour by alpha (0 keeps the palette)
  roofColor: 'vec4',      // merian: as color, on roof surfaces only (wins over color there)
  edgeColor: 'vec4',      // merian: stroke colour of the feature's edges (alpha: how much)
  edgeWidth: 'number',    // merian: factor on strokes.width for the feature's edges
  strokeTexture: 'number', // merian: atlas row 0..3 for the feature's strokes
};

const isObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);

// One expression or literal → a thunk-like {ast} or {lit}; errors pushed with their place.
function compileValue(v, where, errors) {
  if (typeof v === 'boolean' || typeof v === 'number') return { lit: v };
  const r = parseExpression(v);
  if (!r.ok) {
    errors.push(`${where}: col ${r.col}: ${r.reason}`);
    return null;
  }
  return { ast: r.ast };
}

function compileProperty(v, where, errors) {
  if (isObject(v)) {
    const keys = Object.keys(v);
    if (keys.length !== 1 || keys[0] !== 'conditions' || !Array.isArray(v.conditions)) {
      errors.push(`${where}: expected an expression or {"conditions": [[condition, expression], …]}`);
      return null;
    }
    const conditions = v.conditions.map((c, i) => {
      if (!Array.isArray(c) || c.length !== 2) {
        errors.push(`${where}.conditions[${i}]: expected [condition, expression]`);
        return null;
      }
      return [compileValue(c[0], `${where}.conditions[${i}][0]`, errors), compileValue(c[1], `${where}.conditions[${i}][1]`, errors)];
    });
    return { conditions };
  }
  return compileValue(v, where, errors);
}

// Names of ${…} referenced by an AST (for the define cycle check).
function references(ast, out = new Set()) {
  if (!ast || typeof ast !== 'object') return out;
  if (ast.k === 'var') out.add(ast.name);
  if (ast.k === 'str') for (const p of ast.parts) if (typeof p !== 'string') out.add(p.name);
  for (const key of ['a', 'b', 't', 'i']) if (ast[key]) references(ast[key], out);
  for (const x of ast.args ?? []) references(x, out);
  return out;
}

// features: the style's `features` object; name: the style's name (for errors).
// → {ok: true, style} or {ok: false, errors: ['style "<name>": features.<path>: …']}.
export function compileFeatureStyle(features, name) {
  const errors = [];
  const at = (p) => `style "${name}": features${p ? `.${p}` : ''}`;
  if (!isObject(features)) return { ok: false, errors: [`${at('')}: expected an object`] };
  // keys in sorted order, as nlohmann::json iterates them in the C++ runner, so both
  // report the same first error
  const sorted = (o) => Object.keys(o).sort().map((k) => [k, o[k]]);
  const defines = {};
  for (const [k, v] of sorted(isObject(features.defines) ? features.defines : {})) {
    const c = compileValue(v, at(`defines.${k}`), errors);
    if (c) defines[k] = c;
  }
  // a define that refers to itself (directly or through others) has no value
  const state = {};
  const visit = (k, path) => {
    if (state[k] === 'done') return;
    if (state[k] === 'open') {
      errors.push(`${at(`defines.${path[0]}`)}: defines refer to themselves: ${[...path, k].join(' → ')}`);
      return;
    }
    state[k] = 'open';
    for (const r of [...references(defines[k].ast)].sort()) if (r in defines) visit(r, [...path, k]);
    state[k] = 'done';
  };
  for (const k of Object.keys(defines)) if (state[k] !== 'done') visit(k, []);
  const props = {};  // meta last: evaluated after the graphics properties
  for (const [k, v] of sorted(features)) {
    if (k === 'defines') continue;
    if (k === 'meta') {
      if (!isObject(v)) { errors.push(`${at('meta')}: expected an object`); continue; }
      props.meta = {};
      for (const [m, e] of sorted(v)) props.meta[m] = compileValue(e, at(`meta.${m}`), errors);
      continue;
    }
    if (!(k in FEATURE_PROPERTIES)) { errors.push(`${at(k)}: unknown property`); continue; }
    props[k] = compileProperty(v, at(k), errors);
  }
  if (errors.length) return { ok: false, errors };
  return { ok: true, style: { name, defines, props, at } };
}

function run(c, lookup) {
  return c.lit !== undefined ? c.lit : evaluate(c.ast, lookup);
}

// The feature's values of every property the style sets (undefined where no condition
// holds), or {error} naming the style, the property and the reason.
// property(name) → the raw property-table value of this feature (undefined if absent).
export function evaluateFeature(compiled, property) {
  const cache = new Map();
  const lookup = (n) => {
    const d = compiled.defines[n];
    if (!d) return fromProperty(property(n));
    if (!cache.has(n)) cache.set(n, run(d, lookup));
    return cache.get(n);
  };
  const out = {};
  let where = '';
  try {
    for (const [k, p] of Object.entries(compiled.props)) {
      if (k === 'meta') continue;
      where = k;
      let v;
      if (p.conditions) {
        for (let i = 0; i < p.conditions.length; i++) {
          where = `${k}.conditions[${i}][0]`;
          const t = run(p.conditions[i][0], lookup);
          if (typeof t !== 'boolean') throw new EvalFailure(`a condition must be a boolean, got ${typeName(t)}`);
          if (t) { where = `${k}.conditions[${i}][1]`; v = run(p.conditions[i][1], lookup); break; }
        }
      } else {
        v = run(p, lookup);
      }
      const want = FEATURE_PROPERTIES[k];
      if (v !== undefined && typeName(v) !== want) throw new EvalFailure(`must be a ${want}, got ${typeName(v)}`);
      out[k] = v;
    }
    if (compiled.props.meta) {
      out.meta = {};
      for (const [m, e] of Object.entries(compiled.props.meta)) { where = `meta.${m}`; out.meta[m] = run(e, lookup); }
    }
  } catch (e) {
    if (e instanceof EvalFailure) return { error: `${compiled.at(where)}: ${e.reason}` };
    throw e;
  }
  return out;
}
