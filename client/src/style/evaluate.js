// Evaluation of parsed 3D Tiles Styling expressions (client/src/style/parse.js) over one
// feature's properties. The types, operators and built-in functions of the spec
// ("Expressions": Type system, Operators, Built-in functions); server/src/render/
// style_expr_eval.cpp is the same in C++ and both are held to tests/data/style/cases.json.
//
// Values: undefined, null, boolean, number, string, {vec: [x, y(, z(, w))]} (colours are
// vec4, spec "Color"), {re: RegExp, src, flags}. A type error is an EvalFailure with the
// reason; no implicit conversions except string concatenation with '+' (as the spec).
import { parseCssColor, hslToRgb } from './css_color.js';

export class EvalFailure {
  constructor(reason) { this.reason = reason; }
}
const fail = (reason) => { throw new EvalFailure(reason); };

const isVec = (v) => v !== null && typeof v === 'object' && Array.isArray(v.vec);
const isRe = (v) => v !== null && typeof v === 'object' && v.re instanceof RegExp;
const vec = (c) => ({ vec: c });

export function typeName(v) {
  if (v === undefined) return 'undefined';
  if (v === null) return 'null';
  if (isVec(v)) return `vec${v.vec.length}`;
  if (isRe(v)) return 'regExp';
  return typeof v;
}

// String(v) as ES5 (Number.prototype.toString for numbers); vectors as "(x, y, z)".
export function toStr(v) {
  if (isVec(v)) return `(${v.vec.map((x) => String(x)).join(', ')})`;
  if (isRe(v)) return `/${v.src === '' ? '(?:)' : v.src}/${v.flags}`;
  return String(v);
}

// Number(v) as ES5 ToNumber (strings: StrDecimalLiteral, 0x hex, else NaN).
export function toNum(v) {
  if (typeof v === 'number') return v;
  if (typeof v === 'boolean') return v ? 1 : 0;
  if (v === null) return 0;
  if (typeof v === 'string') {
    const s = v.replace(/^[ \t\n\r\f\v]+|[ \t\n\r\f\v]+$/g, '');
    if (s === '') return 0;
    if (/^[+-]?Infinity$/.test(s)) return s[0] === '-' ? -Infinity : Infinity;
    if (/^0[xX][0-9a-fA-F]+$/.test(s)) return parseInt(s.slice(2), 16);
    if (/^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(s)) return parseFloat(s);
    return NaN;
  }
  return NaN;
}

export function toBool(v) {
  if (typeof v === 'boolean') return v;
  if (typeof v === 'number') return v !== 0 && !Number.isNaN(v);
  if (typeof v === 'string') return v !== '';
  return v !== undefined && v !== null;
}

function strictEqual(a, b) {
  if (typeName(a) !== typeName(b)) return false;
  if (isVec(a)) return a.vec.every((x, i) => x === b.vec[i]);
  if (isRe(a)) return a.src === b.src && a.flags === b.flags;
  return a === b;
}

// Component-wise f over numbers or same-size vectors (with a number broadcast where `scalar`).
function zip(what, a, b, f, scalar) {
  if (typeof a === 'number' && typeof b === 'number') return f(a, b);
  if (isVec(a) && isVec(b) && a.vec.length === b.vec.length) return vec(a.vec.map((x, i) => f(x, b.vec[i])));
  if (scalar && isVec(a) && typeof b === 'number') return vec(a.vec.map((x) => f(x, b)));
  if (scalar && typeof a === 'number' && isVec(b)) return vec(b.vec.map((y) => f(a, y)));
  return fail(`${what} needs numbers or vectors of one size, got ${typeName(a)} and ${typeName(b)}`);
}
function map1(what, a, f) {
  if (typeof a === 'number') return f(a);
  if (isVec(a)) return vec(a.vec.map(f));
  return fail(`${what} needs a number or vector, got ${typeName(a)}`);
}
// NaN-propagating min/max (Math.min/Math.max).
const minN = (a, b) => (Number.isNaN(a) || Number.isNaN(b) ? NaN : a < b ? a : b);
const maxN = (a, b) => (Number.isNaN(a) || Number.isNaN(b) ? NaN : a > b ? a : b);
// Math.round: halves towards +infinity.
const roundN = (x) => { const r = Math.floor(x); return x - r >= 0.5 ? r + 1 : r; };

const UNARY = {
  abs: Math.abs, sqrt: Math.sqrt, cos: Math.cos, sin: Math.sin, tan: Math.tan, acos: Math.acos, asin: Math.asin,
  atan: Math.atan, radians: (x) => (x * Math.PI) / 180, degrees: (x) => (x * 180) / Math.PI, sign: Math.sign,
  floor: Math.floor, ceil: Math.ceil, round: roundN, exp: Math.exp, log: Math.log, exp2: (x) => Math.pow(2, x),
  log2: Math.log2, fract: (x) => x - Math.floor(x),
};

const num = (what, v) => (typeof v === 'number' ? v : fail(`${what} needs numbers, got ${typeName(v)}`));
const str = (what, v) => (typeof v === 'string' ? v : fail(`${what} needs a string, got ${typeName(v)}`));
const len = (v) => Math.sqrt(v.vec.reduce((s, x) => s + x * x, 0));


function vecN(n, args) {
  if (args.length === 1 && typeof args[0] === 'number') return vec(new Array(n).fill(args[0]));
  const c = [];
  for (const a of args) {
    if (typeof a === 'number') c.push(a);
    else if (isVec(a)) c.push(...a.vec);
    else fail(`vec${n}() needs numbers or vectors, got ${typeName(a)}`);
  }
  if (c.length !== n) fail(`vec${n}() needs ${n} components, got ${c.length}`);
  return vec(c);
}

function makeRegExp(src, flags) {
  if (!/^i?$/.test(flags)) fail(`regExp() supports the flag 'i' only, got '${flags}'`);
  let re;
  try { re = new RegExp(src, flags); } catch { fail(`regExp(): invalid pattern '${src}'`); }
  return { re, src, flags };
}

function call(fn, a) {
  switch (fn) {
    case 'color': {
      if (a.length === 0) return vec([1, 1, 1, 1]);
      const rgba = parseCssColor(str('color()', a[0]));
      if (!rgba) fail(`color(): not a CSS colour: '${a[0]}'`);
      if (a.length === 2) rgba[3] = num('color()', a[1]);
      return vec(rgba);
    }
    case 'rgb': case 'rgba': {
      const [r, g, b] = a.slice(0, 3).map((x) => num(`${fn}()`, x) / 255);
      return vec([r, g, b, fn === 'rgba' ? num('rgba()', a[3]) : 1]);
    }
    case 'hsl': case 'hsla': {
      const [h, s, l] = a.slice(0, 3).map((x) => num(`${fn}()`, x));
      return vec([...hslToRgb(h, s, l), fn === 'hsla' ? num('hsla()', a[3]) : 1]);
    }
    case 'vec2': return vecN(2, a);
    case 'vec3': return vecN(3, a);
    case 'vec4': return vecN(4, a);
    case 'regExp': return a.length === 0 ? makeRegExp('', '') : makeRegExp(str('regExp()', a[0]), a.length > 1 ? str('regExp()', a[1]) : '');
    case 'isNaN': return Number.isNaN(toNum(a[0]));
    case 'isFinite': return Number.isFinite(toNum(a[0]));
    case 'Boolean': return toBool(a[0]);
    case 'Number': return toNum(a[0]);
    case 'String': return toStr(a[0]);
    case 'atan2': return zip('atan2()', a[0], a[1], Math.atan2, false);
    case 'pow': return zip('pow()', a[0], a[1], Math.pow, false);
    case 'min': return zip('min()', a[0], a[1], minN, true);
    case 'max': return zip('max()', a[0], a[1], maxN, true);
    case 'clamp': return zip('clamp()', zip('clamp()', a[0], a[1], maxN, true), a[2], minN, true);
    case 'mix': {
      const [x, y, t] = a;
      const same = isVec(x) && isVec(y) && x.vec.length === y.vec.length;
      const ok = (typeof x === 'number' && typeof y === 'number' && typeof t === 'number')
        || (same && (typeof t === 'number' || (isVec(t) && t.vec.length === x.vec.length)));
      if (!ok) fail(`mix() needs numbers or vectors of one size, got ${typeName(x)}, ${typeName(y)} and ${typeName(t)}`);
      if (typeof x === 'number') return x + (y - x) * t;
      return vec(x.vec.map((xi, i) => xi + (y.vec[i] - xi) * (typeof t === 'number' ? t : t.vec[i])));
    }
    case 'length': return typeof a[0] === 'number' ? Math.abs(a[0]) : isVec(a[0]) ? len(a[0]) : fail(`length() needs a number or vector, got ${typeName(a[0])}`);
    case 'normalize': return typeof a[0] === 'number' ? Math.sign(a[0]) : isVec(a[0]) ? vec(a[0].vec.map((x) => x / len(a[0]))) : fail(`normalize() needs a number or vector, got ${typeName(a[0])}`);
    case 'distance': {
      const d = zip('distance()', a[0], a[1], (x, y) => x - y, false);
      return typeof d === 'number' ? Math.abs(d) : len(d);
    }
    case 'dot': {
      const p = zip('dot()', a[0], a[1], (x, y) => x * y, false);
      return typeof p === 'number' ? p : p.vec.reduce((s, x) => s + x, 0);
    }
    case 'cross': {
      if (!isVec(a[0]) || !isVec(a[1]) || a[0].vec.length !== 3 || a[1].vec.length !== 3) fail(`cross() needs two vec3, got ${typeName(a[0])} and ${typeName(a[1])}`);
      const [x, y, z] = a[0].vec, [u, v, w] = a[1].vec;
      return vec([y * w - z * v, z * u - x * w, x * v - y * u]);
    }
    default: return map1(`${fn}()`, a[0], UNARY[fn]);
  }
}

const COMPONENTS = { x: 0, y: 1, z: 2, w: 3, r: 0, g: 1, b: 2, a: 3 };

function binary(op, a, b) {
  switch (op) {
    case '===': return strictEqual(a, b);
    case '!==': return !strictEqual(a, b);
    case '<': case '>': case '<=': case '>=': {
      if (typeof a !== 'number' || typeof b !== 'number') fail(`operator '${op}' needs numbers, got ${typeName(a)} and ${typeName(b)}`);
      return op === '<' ? a < b : op === '>' ? a > b : op === '<=' ? a <= b : a >= b;
    }
    case '+':
      if (typeof a === 'string' || typeof b === 'string') return toStr(a) + toStr(b);
      return zip("operator '+'", a, b, (x, y) => x + y, false);
    case '-': return zip("operator '-'", a, b, (x, y) => x - y, false);
    case '*': return zip("operator '*'", a, b, (x, y) => x * y, true);
    case '/': return (typeof a === 'number' && isVec(b)) ? fail(`operator '/' needs numbers or vectors of one size, got number and ${typeName(b)}`) : zip("operator '/'", a, b, (x, y) => x / y, true);
    case '%': return zip("operator '%'", a, b, (x, y) => x % y, false);
    case '=~': case '!~': {
      let hit;
      if (isRe(a) && typeof b === 'string') hit = a.re.test(b);
      else if (typeof a === 'string' && isRe(b)) hit = b.re.test(a);
      else fail(`operator '${op}' needs a regExp and a string, got ${typeName(a)} and ${typeName(b)}`);
      return op === '=~' ? hit : !hit;
    }
    default: return fail(`unknown operator '${op}'`);
  }
}

// ast: parseExpression's. lookup(name) → the value of ${name} (a define or a property).
export function evaluate(ast, lookup) {
  const ev = (n) => {
    switch (n.k) {
      case 'lit': return n.v;
      case 'str': return n.parts.map((p) => (typeof p === 'string' ? p : toStr(lookup(p.name)))).join('');
      case 'var': return lookup(n.name);
      case 'un': {
        const a = ev(n.a);
        if (n.op === '!') return typeof a === 'boolean' ? !a : fail(`operator '!' needs a boolean, got ${typeName(a)}`);
        return map1(`operator '${n.op}'`, a, n.op === '-' ? (x) => -x : (x) => x);
      }
      case 'bin': {
        if (n.op === '&&' || n.op === '||') {
          const a = ev(n.a);
          if (typeof a !== 'boolean') fail(`operator '${n.op}' needs booleans, got ${typeName(a)}`);
          if (n.op === '&&' ? !a : a) return a;
          const b = ev(n.b);
          return typeof b === 'boolean' ? b : fail(`operator '${n.op}' needs booleans, got ${typeName(b)}`);
        }
        return binary(n.op, ev(n.a), ev(n.b));
      }
      case 'cond': {
        const t = ev(n.t);
        if (typeof t !== 'boolean') fail(`'?' needs a boolean test, got ${typeName(t)}`);
        return t ? ev(n.a) : ev(n.b);
      }
      case 'member': {
        const a = ev(n.a);
        const i = COMPONENTS[n.name];
        if (isVec(a) && i !== undefined && i < a.vec.length) return a.vec[i];
        return fail(`${typeName(a)} has no member '${n.name}'`);
      }
      case 'index': {
        const a = ev(n.a), i = ev(n.i);
        if (isVec(a) && typeof i === 'number' && Number.isInteger(i) && i >= 0 && i < a.vec.length) return a.vec[i];
        return fail(`${typeName(a)} has no element [${toStr(i)}]`);
      }
      case 'method': {
        const a = ev(n.a);
        const args = n.args.map(ev);
        if (n.name === 'toString') return toStr(a);
        if (!isRe(a)) return fail(`${typeName(a)} has no method '${n.name}'`);
        const s = str(`${n.name}()`, args[0]);
        if (n.name === 'test') return a.re.test(s);
        const m = a.re.exec(s);
        return m === null ? null : m[1];
      }
      case 'call': return call(n.fn, n.args.map(ev));
      default: return fail(`unknown node ${n.k}`);
    }
  };
  return ev(ast);
}

// A property value from a property table → a styling value (arrays of 2–4 numbers are vectors).
export function fromProperty(v) {
  if (Array.isArray(v) || ArrayBuffer.isView(v)) {
    const a = Array.from(v);
    return a.length >= 2 && a.length <= 4 && a.every((x) => typeof x === 'number') ? vec(a) : toStr(a.join(','));
  }
  if (typeof v === 'bigint') return Number(v);
  return v;
}

// The case files' JSON form of a value (NaN, ±Infinity and undefined have no JSON literal).
export function encodeValue(v) {
  if (v === undefined) return { undefined: true };
  if (typeof v === 'number' && !Number.isFinite(v)) return { number: String(v) };
  if (isVec(v)) return { [`vec${v.vec.length}`]: v.vec };
  if (isRe(v)) return { regExp: [v.src, v.flags] };
  return v;
}
