// client/src/gl/pass_graph.js: the real passes.json conforms; every broken variant of
// tests/data/passes/broken.json is refused with the reason the case names
// (tests/server/render_pass_graph.test.cpp runs the same cases in C++); the scene
// scale of client/src/gl/program.js against tests/data/passes/scene_scale.json.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { passGraphFailure } from '../../client/src/gl/pass_graph.js';
import { sceneScale, setUniform, uniformOf } from '../../client/src/gl/program.js';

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

const scenes = read('../data/passes/scene_scale.json');

test('the scene scale: every case of scene_scale.json', () => {
  for (const c of scenes.cases) assert.equal(sceneScale(c.radius, c.reference), c.scale, c.name);
});

test('fog and fade distances are the uniforms that scale with the scene, by the root box', () => {
  assert.equal(graph.scene_scale.reference_radius, scenes.reference_radius);
  const scaled = graph.passes.flatMap((p) => Object.entries(p.uniforms ?? {}).filter(([, u]) => u.scale === 'scene').map(([n]) => `${p.name}/${n}`));
  assert.deepEqual(scaled.sort(), scenes.scaled);
  // what the runner uploads (the WebGL2 twin of pass_runner.cpp set_uniform)
  const fog = graph.passes.find((p) => p.name === 'fog');
  const style = read('../../config/styles/default.json');
  const uploaded = (sceneRadius) => {
    let got = null;
    const gl = { uniform1fv: (loc, data) => { got = [loc, Array.from(data)]; } };
    setUniform(gl, uniformOf('u_fog_start', fog.uniforms.u_fog_start, 7), { camera: { sceneRadius }, style, sceneReference: graph.scene_scale.reference_radius });
    return got;
  };
  assert.deepEqual(uploaded(undefined), [7, [style.fog.start]]);
  assert.deepEqual(uploaded(970.7), [7, [style.fog.start]]);
  assert.deepEqual(uploaded(9707), [7, [Math.fround(style.fog.start * 9.707)]]);
  // an unscaled uniform keeps its value
  let color = null;
  setUniform({ uniform3fv: (loc, data) => { color = Array.from(data); } }, uniformOf('u_fog_color', fog.uniforms.u_fog_color, 1),
    { camera: { sceneRadius: 9707 }, style, sceneReference: 1000 });
  assert.deepEqual(color, style.fog.color.map(Math.fround));
});
