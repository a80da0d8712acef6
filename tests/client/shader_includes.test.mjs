// The shader include rule (shaders/README.md "Includes") as the browser runner
// resolves it: expansion of the real shaders, and the errors for broken directives.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { expandIncludes } from '../../client/src/gl/load.js';
import { repoRoot } from '../support/paths.mjs';

const shaders = path.join(repoRoot, 'shaders');
const fromFolder = async (file) => readFileSync(path.join(shaders, file), 'utf8');

test('every shader that includes the screen-door snippet gets its text in place of the line', async () => {
  const snippet = readFileSync(path.join(shaders, 'common_screen_door.glsl'), 'utf8');
  const facade = readFileSync(path.join(shaders, 'common_facade.glsl'), 'utf8');
  for (const f of ['gbuffer.frag', 'strokes.frag', 'shadow_volume.frag', 'ground_shadow.frag']) {
    const text = readFileSync(path.join(shaders, f), 'utf8');
    const out = await expandIncludes(f, text, fromFolder);
    assert.ok(!out.includes('#include'), f);
    assert.ok(out.startsWith('#version 300 es\n'), f);
    assert.equal(out, text.replace('#include "common_screen_door.glsl"\n', snippet).replace('#include "common_facade.glsl"\n', facade), f);
    assert.equal(out.split('bool faded_out()').length, 2, `${f}: faded_out defined once`);
  }
});

test('a shader without includes is unchanged', async () => {
  const text = readFileSync(path.join(shaders, 'compose.frag'), 'utf8');
  assert.equal(await expandIncludes('compose.frag', text, fromFolder), text);
});

test('broken directives are errors naming the file and line', async () => {
  const snippets = { 'a.glsl': 'float a() { return 1.0; }\n', 'nested.glsl': '#include "a.glsl"\n' };
  const fetchSnippet = async (f) => {
    if (!(f in snippets)) throw new Error('HTTP 404');
    return snippets[f];
  };
  const cases = [
    ['x\n#include "../a.glsl"\n', /shader s\.frag:2: #include takes one plain \.glsl file name in quotes$/],
    ['#include "a.frag"\n', /shader s\.frag:1: #include takes one plain/],
    ['#include "a.glsl" trailing\n', /shader s\.frag:1: #include takes one plain/],
    ['#include "a.glsl\n', /shader s\.frag:1: #include takes one plain/],
    ['\n\n#include "missing.glsl"\n', /shader s\.frag:3: cannot read missing\.glsl \(HTTP 404\)$/],
    ['#include "nested.glsl"\n', /shader s\.frag:1: nested\.glsl includes another file \(snippets include nothing\)$/],
  ];
  for (const [text, want] of cases) await assert.rejects(expandIncludes('s.frag', text, fetchSnippet), want, JSON.stringify(text));
  assert.equal(await expandIncludes('s.frag', 'x\n#include "a.glsl"\ny', fetchSnippet), 'x\nfloat a() { return 1.0; }\ny\n');
});
