// client/src/gl/pass_graph.js: the real passes.json conforms; every broken variant of
// tests/data/passes/broken.json is refused with the reason the case names
// (tests/server/render_pass_graph.test.cpp runs the same cases in C++).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { passGraphFailure } from '../../client/src/gl/pass_graph.js';

const read = (rel) => JSON.parse(readFileSync(fileURLToPath(new URL(rel, import.meta.url)), 'utf8'));
const graph = read('../../shaders/passes.json');
const schema = read('../../shaders/passes.schema.json');
const { cases } = read('../data/passes/broken.json');

// RFC 6901 pointer → [parent, last key] in doc.
function locate(doc, pointer) {
  const parts = pointer.split('/').slice(1).map((s) => s.replace(/~1/g, '/').replace(/~0/g, '~'));
  const last = parts.pop();
  let cur = doc;
  for (const p of parts) cur = cur[p];
  return [cur, last];
}

function edited(doc, edits) {
  const out = structuredClone(doc);
  for (const e of edits) {
    if ('set' in e) {
      const [parent, key] = locate(out, e.set);
      parent[key] = e.value;
    } else {
      const [parent, key] = locate(out, e.remove);
      if (Array.isArray(parent)) parent.splice(Number(key), 1);
      else delete parent[key];
    }
  }
  return out;
}

test('the real passes.json conforms to its schema and names only its targets', () => {
  assert.equal(passGraphFailure(graph, schema), null);
});

test('every broken variant is refused with the reason its case names', () => {
  assert.ok(cases.length > 20);
  for (const c of cases) {
    const reason = passGraphFailure(edited(graph, c.edits), schema);
    assert.ok(reason, `${c.name}: accepted`);
    if (c.at !== undefined) {
      const prefix = `passes.json: ${c.at}`;
      assert.ok(reason.startsWith(`${prefix}: `) || reason.startsWith(`${prefix}/`), `${c.name}: ${reason}`);
    } else {
      assert.equal(reason, c.error, c.name);
    }
  }
});

test('a schema keyword the validator does not know is refused, not ignored', () => {
  assert.throws(() => passGraphFailure(graph, { ...schema, oneOf: [true] }), /keyword oneOf is not supported/);
});
