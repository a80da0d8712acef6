// The JS style validator (client/src/gl/style.js) against the same cases as the C++
// one (tests/server/render_style_cases.json, render_style.test.cpp).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { validateStyle } from '../../client/src/gl/style.js';
import { repoRoot } from '../support/paths.mjs';

const read = (p) => JSON.parse(readFileSync(path.join(repoRoot, p), 'utf8'));

// RFC 7386 JSON merge patch, as nlohmann::json::merge_patch.
function mergePatch(target, patch) {
  if (patch === null || typeof patch !== 'object' || Array.isArray(patch)) return patch;
  const out = target && typeof target === 'object' && !Array.isArray(target) ? { ...target } : {};
  for (const [k, v] of Object.entries(patch)) {
    if (v === null) delete out[k];
    else out[k] = mergePatch(out[k], v);
  }
  return out;
}

test('shipped styles are valid', () => {
  const names = readdirSync(path.join(repoRoot, 'config/styles')).filter((f) => f.endsWith('.json'));
  assert.ok(names.length >= 8);
  for (const f of names) assert.deepEqual(validateStyle(read(`config/styles/${f}`)), [], f);
});

test('bad styles are rejected naming the field, as in C++', () => {
  const base = read('config/styles/default.json');
  const { cases } = read('tests/server/render_style_cases.json');
  assert.ok(cases.length > 10);
  for (const c of cases) {
    const errors = validateStyle(mergePatch(base, c.patch));
    assert.ok(errors.length > 0, `accepted ${JSON.stringify(c.patch)}`);
    assert.ok(errors[0].startsWith(`${c.error}:`), `${JSON.stringify(c.patch)} gave ${errors[0]}`);
  }
});

test('not an object', () => {
  assert.notDeepEqual(validateStyle([]), []);
  assert.notDeepEqual(validateStyle(null), []);
});
