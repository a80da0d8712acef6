// client/src/core/glb.js on JS-built fixtures: good tiles decode to the values put
// in, broken ones give error values (never exceptions).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseGlb, featureProperties, SURFACE_NAMES } from '../../client/src/core/glb.js';
import { buildTileGlb, dracoDecoder, boxesMesh } from './helpers/glb_builder.mjs';
import { BOXES } from './fixtures/boxes.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const fixture = (name) => readFileSync(path.join(here, 'fixtures/glb', name));
const draco = await dracoDecoder();

function checkGood(r, label) {
  assert.ok(r.ok, `${label}: ${r.error}`);
  const c = r.value;
  assert.equal(c.featureCount, BOXES.length);
  assert.equal(c.propertyTable.count, BOXES.length);
  assert.equal(c.positions.length, c.vertexCount * 3);
  assert.equal(c.normals.length, c.vertexCount * 3);
  assert.equal(c.featureIds.length, c.vertexCount);
  assert.equal(c.indices.length, 12 * 3 * BOXES.length, '12 triangles per box');
  assert.ok(c.outlineIndices.length > 0 && c.outlineIndices.length % 2 === 0);
  assert.ok(Math.max(...c.outlineIndices) < c.vertexCount);
  // 12 box edges, each once per adjacent face: 24 line pairs per box.
  assert.equal(c.outlineIndices.length / 2, 24 * BOXES.length);
  BOXES.forEach((b, i) => {
    const row = featureProperties(c, i);
    assert.equal(row.height, b.h);
    assert.equal(row.min_height, b.minHeight ?? 0);
    assert.equal(row.name, b.props.name ?? '');
    assert.equal(row.levels, b.props.levels ?? null, 'levels noData -1 reads as null');
    assert.equal(row.source_id, b.props.source_id ?? `way/${1000 + i}`);
    assert.equal(row.building, b.props.building ?? 'yes');
    assert.equal(row.fallbacks, b.props.fallbacks ?? '');
  });
  // Every vertex of feature i lies in box i (glTF y-up: x east, y up, z -north).
  const tol = 0.01;
  for (let v = 0; v < c.vertexCount; v++) {
    const b = BOXES[c.featureIds[v]];
    const [x, y, z] = [c.positions[3 * v], c.positions[3 * v + 1], c.positions[3 * v + 2]];
    assert.ok(x >= b.x - tol && x <= b.x + b.w + tol, `vertex ${v} x ${x}`);
    assert.ok(y >= (b.minHeight ?? 0) - tol && y <= b.h + tol, `vertex ${v} y ${y}`);
    assert.ok(-z >= b.y - tol && -z <= b.y + b.d + tol, `vertex ${v} z ${z}`);
  }
  // Flat normals are unit axis vectors.
  for (let v = 0; v < c.vertexCount; v++) {
    const n = c.normals.subarray(3 * v, 3 * v + 3);
    assert.ok(Math.abs(Math.hypot(...n) - 1) < 0.01);
  }
}

test('Draco glb decodes positions, normals, feature ids, outline and properties', () => {
  checkGood(parseGlb(fixture('good.glb'), { draco, name: 'good.glb' }), 'good.glb');
});

test('uncompressed glb decodes to the same content', () => {
  const r = parseGlb(fixture('good-plain.glb'), { name: 'good-plain.glb' });
  checkGood(r, 'good-plain.glb');
  const m = boxesMesh(BOXES);
  assert.deepEqual(Array.from(r.value.positions), Array.from(m.positions));
});

test('fixtures are up to date with the builder', async () => {
  const built = await buildTileGlb(BOXES);
  assert.deepEqual(Buffer.from(built.glb), fixture('good.glb'));
});

// Surface tags (docs/tile-format.md "Surface tags"): roof vertices face up, walls are
// vertical, ground faces down; the building feature ids are unaffected.
for (const name of ['good-surfaces.glb', 'good-surfaces-plain.glb']) {
  test(`${name}: surface tags decode (_FEATURE_ID_1, 0 ground, 1 wall, 2 roof)`, () => {
    const r = parseGlb(fixture(name), { draco, name });
    checkGood(r, name);
    assert.deepEqual(r.warnings, []);
    const c = r.value;
    assert.ok(c.surfaces instanceof Uint8Array);
    assert.equal(c.surfaces.length, c.vertexCount);
    const count = [0, 0, 0];
    for (let v = 0; v < c.vertexCount; v++) {
      const s = c.surfaces[v];
      const ny = c.normals[3 * v + 1];
      count[s] += 1;
      if (SURFACE_NAMES[s] === 'roof') assert.ok(ny > 0.99, `roof vertex ${v} faces up`);
      else if (SURFACE_NAMES[s] === 'wall') assert.ok(Math.abs(ny) < 0.01, `wall vertex ${v} is vertical`);
      else assert.ok(ny < -0.99, `ground vertex ${v} faces down`);
    }
    // per box: 4 roof, 4 ground, 16 wall vertices (before Draco splits or merges)
    assert.ok(count.every((n) => n > 0));
    assert.equal(count[1], 4 * count[2]);
  });
}

test('a tile without surface tags has surfaces null', () => {
  const r = parseGlb(fixture('good.glb'), { draco, name: 'good.glb' });
  assert.equal(r.value.surfaces, null);
});

test('Draco glb without a decoder is an error value', () => {
  const r = parseGlb(fixture('good.glb'), { name: 'good.glb' });
  assert.equal(r.ok, false);
  assert.match(r.error, /Draco/);
});

const broken = {
  'empty.glb': /shorter than a GLB header/,
  'truncated.glb': /truncated|runs past/,
  'bad-magic.glb': /magic/,
  'bad-json.glb': /JSON/,
  'no-bin.glb': /BIN/,
  'draco-corrupt.glb': /Draco/,
  'outline-out-of-range.glb': /CESIUM_primitive_outline.*vertex count/,
  'feature-count-mismatch.glb': /rows but EXT_mesh_features declares/,
  'string-offsets-out-of-range.glb': /name.*(offsets|bytes)/,
  'bufferview-outside-bin.glb': /outside the .*BIN chunk/,
  'unknown-required-extension.glb': /EXT_meshopt_compression/,
  'feature-id-out-of-range.glb': /_FEATURE_ID_0 value/,
  'surface-set-malformed.glb': /"surface" set needs an attribute and featureCount 3 or 9/,
  'surface-out-of-range.glb': /_FEATURE_ID_1 \(surface\) value 4/,
};

for (const [name, pattern] of Object.entries(broken)) {
  test(`broken fixture ${name} gives a clear error value`, () => {
    let r;
    assert.doesNotThrow(() => { r = parseGlb(fixture(name), { draco, name }); });
    assert.equal(r.ok, false, `${name} should fail`);
    assert.match(r.error, pattern);
    assert.ok(r.error.startsWith(name), `error names the object: ${r.error}`);
  });
}

test('every glb fixture is covered by a test', () => {
  const files = readdirSync(path.join(here, 'fixtures/glb')).filter((f) => f.endsWith('.glb'));
  for (const f of files) assert.ok(f.startsWith('good') || f in broken, `${f} untested`);
});

test('non-buffer input is an error value', () => {
  for (const input of [null, undefined, 'glTF', 42, {}]) {
    const r = parseGlb(input, { draco });
    assert.equal(r.ok, false);
  }
});

test('random byte flips never throw', () => {
  const good = fixture('good.glb');
  let seed = 12345;
  const rand = () => ((seed = (seed * 1103515245 + 12345) & 0x7fffffff) / 0x7fffffff);
  let failures = 0;
  for (let i = 0; i < 200; i++) {
    const b = Buffer.from(good);
    for (let k = 0; k < 4; k++) b[Math.floor(rand() * b.length)] = Math.floor(rand() * 256);
    const r = parseGlb(b, { draco, name: 'flipped' });
    assert.equal(typeof r.ok, 'boolean');
    if (!r.ok) failures += 1;
  }
  assert.ok(failures > 0, 'some flipped inputs must be detected');
});

test('good fixtures carry POSITION min/max (no warnings)', () => {
  const r = parseGlb(fixture('good.glb'), { draco, name: 'good.glb' });
  assert.deepEqual(r.warnings, []);
});
