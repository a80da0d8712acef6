// 3D Tiles Styling expressions (3D Tiles 1.1 specification, Styling, "Expressions"):
// tokenizer and recursive-descent parser of the ES5 subset the spec allows. No GL,
// runs in node and the browser. server/src/render/style_expr_parse.cpp is the same
// grammar in C++; both are held to tests/data/style/cases.json, error texts included.
//
// parseExpression(text) → { ok: true, ast } or { ok: false, col, reason } (col 1-based).
// AST nodes: {k: 'lit', v} · {k: 'str', parts: [string | {name}]} (interpolated ${…}) ·
// {k: 'var', name} · {k: 'un', op, a} · {k: 'bin', op, a, b} · {k: 'cond', t, a, b} ·
// {k: 'call', fn, args} · {k: 'member', a, name} · {k: 'index', a, i} ·
// {k: 'method', a, name, args}.

// Built-in functions and how many arguments each takes [min, max] (spec "Built-in functions").
export const FUNCTIONS = {
  color: [0, 2], rgb: [3, 3], rgba: [4, 4], hsl: [3, 3], hsla: [4, 4],
  vec2: [1, 2], vec3: [1, 3], vec4: [1, 4],
  regExp: [0, 2], isNaN: [1, 1], isFinite: [1, 1], Boolean: [1, 1], Number: [1, 1], String: [1, 1],
  abs: [1, 1], sqrt: [1, 1], cos: [1, 1], sin: [1, 1], tan: [1, 1], acos: [1, 1], asin: [1, 1], atan: [1, 1],
  radians: [1, 1], degrees: [1, 1], sign: [1, 1], floor: [1, 1], ceil: [1, 1], round: [1, 1], exp: [1, 1],
  log: [1, 1], exp2: [1, 1], log2: [1, 1], fract: [1, 1], length: [1, 1], normalize: [1, 1],
  atan2: [2, 2], pow: [2, 2], min: [2, 2], max: [2, 2], distance: [2, 2], dot: [2, 2], cross: [2, 2],
  clamp: [3, 3], mix: [3, 3],
};
export const METHODS = { test: [1, 1], exec: [1, 1], toString: [0, 0] };

const PUNCT = ['===', '!==', '<=', '>=', '&&', '||', '=~', '!~', '(', ')', '[', ']', ',', '.', '?', ':', '!', '+', '-', '*', '/', '%', '<', '>'];
const ESCAPES = { n: '\n', t: '\t', r: '\r', b: '\b', f: '\f', v: '\v', '0': '\0', '\\': '\\', "'": "'", '"': '"', '/': '/' };

class SyntaxFailure {
  constructor(pos, reason) { this.pos = pos; this.reason = reason; }
}

// `${name}`, `${feature.name}`, `${feature['name']}` → the property name.
function variableName(body, pos) {
  let m = /^feature\.(.+)$/.exec(body);
  if (m) return m[1];
  m = /^feature\[(['"])(.*)\1\]$/.exec(body);
  if (m) return m[2];
  if (body === '') throw new SyntaxFailure(pos, 'empty variable ${}');
  return body;
}

function tokenize(text) {
  const tokens = [];
  let i = 0;
  const isDigit = (c) => c >= '0' && c <= '9';
  const isIdStart = (c) => /[A-Za-z_$]/.test(c);
  while (i < text.length) {
    const c = text[i];
    if (c === ' ' || c === '\t' || c === '\n' || c === '\r') { i++; continue; }
    const start = i;
    if (c === '$' && text[i + 1] === '{') {
      const end = text.indexOf('}', i + 2);
      if (end < 0) throw new SyntaxFailure(start, 'unterminated variable ${');
      tokens.push({ t: 'var', v: variableName(text.slice(i + 2, end), start), pos: start });
      i = end + 1;
      continue;
    }
    if (isDigit(c) || (c === '.' && isDigit(text[i + 1] || ''))) {
      const m = /^(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?/.exec(text.slice(i));
      i += m[0].length;
      if (i < text.length && (isIdStart(text[i]) || isDigit(text[i]))) throw new SyntaxFailure(i, `unexpected '${text[i]}' after a number`);
      tokens.push({ t: 'num', v: Number(m[0]), pos: start });
      continue;
    }
    if (c === '"' || c === "'") {
      // parts: literal text and ${…} variables, interpolated at evaluation
      const parts = [];
      let s = '';
      i++;
      for (;;) {
        if (i >= text.length) throw new SyntaxFailure(start, 'unterminated string');
        const d = text[i];
        if (d === c) { i++; break; }
        if (d === '\\') {
          const e = text[i + 1];
          if (e === 'u' && /^[0-9a-fA-F]{4}$/.test(text.slice(i + 2, i + 6))) {
            s += String.fromCharCode(parseInt(text.slice(i + 2, i + 6), 16));
            i += 6;
          } else if (e !== undefined && e in ESCAPES) {
            s += ESCAPES[e];
            i += 2;
          } else {
            throw new SyntaxFailure(i, 'bad escape in string');
          }
          continue;
        }
        if (d === '$' && text[i + 1] === '{') {
          const end = text.indexOf('}', i + 2);
          if (end < 0) throw new SyntaxFailure(i, 'unterminated variable ${');
          if (s) parts.push(s);
          s = '';
          parts.push({ name: variableName(text.slice(i + 2, end), i) });
          i = end + 1;
          continue;
        }
        s += d;
        i++;
      }
      if (s || parts.length === 0) parts.push(s);
      tokens.push({ t: 'str', v: parts, pos: start });
      continue;
    }
    if (isIdStart(c)) {
      const m = /^[A-Za-z_$][A-Za-z0-9_$]*/.exec(text.slice(i));
      i += m[0].length;
      tokens.push({ t: 'id', v: m[0], pos: start });
      continue;
    }
    if (text.startsWith('==', i) && !text.startsWith('===', i)) throw new SyntaxFailure(i, "'==' is not in the styling language, use '==='");
    if (text.startsWith('!=', i) && !text.startsWith('!==', i)) throw new SyntaxFailure(i, "'!=' is not in the styling language, use '!=='");
    const p = PUNCT.find((q) => text.startsWith(q, i));
    if (!p) throw new SyntaxFailure(i, `unexpected character '${c}'`);
    tokens.push({ t: 'op', v: p, pos: start });
    i += p.length;
  }
  tokens.push({ t: 'end', v: '', pos: text.length });
  return tokens;
}

const describe = (tok) => (tok.t === 'end' ? 'the end' : tok.t === 'str' ? 'a string' : tok.t === 'num' ? 'a number'
  : tok.t === 'var' ? `\${${tok.v}}` : `'${tok.v}'`);

// Binary operators by precedence, lowest first (ES5 precedence; =~ and !~ bind like ===).
const LEVELS = [['||'], ['&&'], ['===', '!==', '=~', '!~'], ['<', '>', '<=', '>='], ['+', '-'], ['*', '/', '%']];
const CONSTANTS = { true: true, false: false, null: null, undefined, NaN, Infinity };

function parser(tokens) {
  let at = 0;
  const peek = () => tokens[at];
  const next = () => tokens[at++];
  const isOp = (v) => peek().t === 'op' && peek().v === v;
  const expect = (v) => {
    if (!isOp(v)) throw new SyntaxFailure(peek().pos, `expected '${v}', got ${describe(peek())}`);
    return next();
  };
  const args = (name, [lo, hi], pos) => {
    expect('(');
    const out = [];
    if (!isOp(')')) {
      for (;;) {
        out.push(conditional());
        if (!isOp(',')) break;
        next();
      }
    }
    expect(')');
    if (out.length < lo || out.length > hi) {
      const want = lo === hi ? `${lo}` : `${lo} to ${hi}`;
      throw new SyntaxFailure(pos, `${name}() takes ${want} argument${hi === 1 && lo === 1 ? '' : 's'}, got ${out.length}`);
    }
    return out;
  };
  const primary = () => {
    const tok = next();
    if (tok.t === 'num') return { k: 'lit', v: tok.v };
    if (tok.t === 'str') return { k: 'str', parts: tok.v };
    if (tok.t === 'var') return { k: 'var', name: tok.v };
    if (tok.t === 'op' && tok.v === '(') {
      const e = conditional();
      expect(')');
      return e;
    }
    if (tok.t === 'id') {
      if (tok.v in CONSTANTS) return { k: 'lit', v: CONSTANTS[tok.v] };
      if (tok.v === 'Math') {
        expect('.');
        const m = next();
        if (m.t === 'id' && m.v === 'PI') return { k: 'lit', v: Math.PI };
        if (m.t === 'id' && m.v === 'E') return { k: 'lit', v: Math.E };
        throw new SyntaxFailure(m.pos, `unknown constant Math.${m.v}`);
      }
      if (!Object.hasOwn(FUNCTIONS, tok.v)) throw new SyntaxFailure(tok.pos, `unknown identifier '${tok.v}'`);
      if (!isOp('(')) throw new SyntaxFailure(peek().pos, `expected '(' after ${tok.v}, got ${describe(peek())}`);
      return { k: 'call', fn: tok.v, args: args(tok.v, FUNCTIONS[tok.v], tok.pos) };
    }
    throw new SyntaxFailure(tok.pos, `expected an operand, got ${describe(tok)}`);
  };
  const postfix = () => {
    let e = primary();
    for (;;) {
      if (isOp('.')) {
        next();
        const name = next();
        if (name.t !== 'id') throw new SyntaxFailure(name.pos, `expected a member name after '.', got ${describe(name)}`);
        if (isOp('(')) {
          if (!Object.hasOwn(METHODS, name.v)) throw new SyntaxFailure(name.pos, `unknown method '${name.v}'`);
          e = { k: 'method', a: e, name: name.v, args: args(name.v, METHODS[name.v], name.pos) };
        } else {
          e = { k: 'member', a: e, name: name.v };
        }
      } else if (isOp('[')) {
        next();
        const i = conditional();
        expect(']');
        e = { k: 'index', a: e, i };
      } else {
        return e;
      }
    }
  };
  const unary = () => {
    if (isOp('!') || isOp('-') || isOp('+')) {
      const op = next().v;
      return { k: 'un', op, a: unary() };
    }
    return postfix();
  };
  const binary = (level) => {
    if (level === LEVELS.length) return unary();
    let a = binary(level + 1);
    while (peek().t === 'op' && LEVELS[level].includes(peek().v)) {
      const op = next().v;
      a = { k: 'bin', op, a, b: binary(level + 1) };
    }
    return a;
  };
  const conditional = () => {
    const t = binary(0);
    if (!isOp('?')) return t;
    next();
    const a = conditional();
    expect(':');
    return { k: 'cond', t, a, b: conditional() };
  };
  return () => {
    const e = conditional();
    if (peek().t !== 'end') throw new SyntaxFailure(peek().pos, `expected the end, got ${describe(peek())}`);
    return e;
  };
}

export function parseExpression(text) {
  if (typeof text !== 'string') return { ok: false, col: 1, reason: 'expected an expression string' };
  try {
    const tokens = tokenize(text);
    if (tokens.length === 1) return { ok: false, col: 1, reason: 'empty expression' };
    return { ok: true, ast: parser(tokens)() };
  } catch (e) {
    if (e instanceof SyntaxFailure) return { ok: false, col: e.pos + 1, reason: e.reason };
    throw e;
  }
}
