// 3D Tiles Styling in the browser's runner (client/src/style) against the case file both
// runners read (tests/data/style/cases.json; tests/server/style_cases.test.cpp runs the
// same cases through server/src/render/style_expr*.cpp and feature_style.cpp).
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { parseExpression } from '../../client/src/style/parse.js';
import { evaluate, encodeValue, EvalFailure, fromProperty } from '../../client/src/style/evaluate.js';
import { compileFeatureStyle, evaluateFeature } from '../../client/src/style/feature_style.js';

const cases = JSON.parse(fs.readFileSync(new URL('../data/style/cases.json', import.meta.url), 'utf8'));

// Equal JSON with numbers within 1e-12 relative (libm differs in the last bits).
function close(a, b) {
  if (typeof a === 'number' && typeof b === 'number') return a === b || Math.abs(a - b) <= 1e-12 * Math.max(1, Math.abs(a), Math.abs(b));
  if (Array.isArray(a)) return Array.isArray(b) && a.length === b.length && a.every((x, i) => close(x, b[i]));
  if (a && typeof a === 'object') {
    return b && typeof b === 'object' && !Array.isArray(b) && Object.keys(a).length === Object.keys(b).length
      && Object.keys(a).every((k) => k in b && close(a[k], b[k]));
  }
  return a === b;
}

const encodeAll = (o) => Object.fromEntries(Object.entries(o).map(([k, v]) => [k, k === 'meta'
  ? Object.fromEntries(Object.entries(v).map(([m, x]) => [m, encodeValue(x)])) : encodeValue(v)]));

test('every expression of the case file gives its value, evaluation error or syntax error', () => {
  assert.ok(cases.expressions.length > 200);
  for (const c of cases.expressions) {
    const r = parseExpression(c.expression);
    if (c.syntax) {
      assert.equal(r.ok, false, `${c.expression} parsed`);
      assert.deepEqual({ col: r.col, reason: r.reason }, c.syntax, c.expression);
      continue;
    }
    assert.ok(r.ok, `${c.expression}: col ${r.col}: ${r.reason}`);
    let got;
    try {
      got = { value: encodeValue(evaluate(r.ast, (n) => fromProperty(cases.feature[n]))) };
    } catch (e) {
      if (!(e instanceof EvalFailure)) throw e;
      got = { error: e.reason };
    }
    if (c.error) assert.deepEqual(got, { error: c.error }, c.expression);
    else assert.ok(close(got.value, c.value), `${c.expression}: ${JSON.stringify(got)} ≠ ${JSON.stringify(c.value)}`);
  }
});

test('feature styles (the spec examples, NPR properties) give the same values per feature', () => {
  for (const s of cases.styles) {
    const c = compileFeatureStyle(s.features, s.name);
    assert.ok(c.ok, c.errors && c.errors.join('; '));
    for (const f of s.cases) {
      const r = evaluateFeature(c.style, (n) => f.properties[n]);
      assert.equal(r.error, undefined, r.error);
      const got = encodeAll(r);
      assert.ok(close(got, f.result), `${s.name} ${JSON.stringify(f.properties)}: ${JSON.stringify(got)}`);
    }
  }
});

test('malformed styles are refused, every error naming the style, the property and the column', () => {
  for (const s of cases.malformed) {
    const c = compileFeatureStyle(s.features, s.name);
    assert.equal(c.ok, false, s.name);
    assert.deepEqual(c.errors, s.errors);
    for (const e of c.errors) assert.ok(e.startsWith(`style "${s.name}": features.`), e);
  }
});

test('evaluation failures name the style and the property', () => {
  for (const s of cases.runtime) {
    const c = compileFeatureStyle(s.features, s.name);
    assert.ok(c.ok);
    assert.equal(evaluateFeature(c.style, (n) => s.properties[n]).error, s.error);
  }
});
