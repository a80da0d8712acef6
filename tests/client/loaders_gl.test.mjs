// loaders.gl (npm @loaders.gl/core + gltf + draco) as a third-party reader of our
// tiles in node, with the options docs/clients.md documents: every Helsinki tile's
// feature ids, surface tags and property columns equal what merian's own reader
// (client/src/core/glb.js) gives. Without those options loaders.gl names the
// Draco generic attributes CUSTOM_ATTRIBUTE_<id>, so _FEATURE_ID_0 is missing.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, existsSync } from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { parseGlb } from '../../client/src/core/glb.js';
import { dracoDecoder } from './helpers/glb_builder.mjs';

// A column's rows, each a variable-length array's elements as flat numbers: loaders.gl
// gives a typed array per row (entrances: [x, z, x, z] Int16Array), merian's reader one
// array of VEC2 per row; other values as they are.
const rows = (column) => Array.from(column, (v) => (ArrayBuffer.isView(v) || Array.isArray(v) ? Array.from(v).flat(Infinity).map(Number) : v));

const require = createRequire(import.meta.url);
const dir = process.env.MERIAN_HELSINKI_TILESET;
let loaders = null;
try {
  loaders = { ...(await import('@loaders.gl/core')), ...(await import('@loaders.gl/gltf')) };
} catch {
  loaders = null;
}
const skip = !dir ? 'MERIAN_HELSINKI_TILESET is not set (tile Helsinki first)' : !loaders ? 'npm @loaders.gl/* not installed' : false;

// The Draco unique ids of the generic attributes, from the tile itself
// (KHR_draco_mesh_compression.attributes), as a loaders.gl user passes them.
function extraAttributes(json) {
  const out = {};
  for (const mesh of json.meshes) {
    for (const prim of mesh.primitives) {
      for (const [name, id] of Object.entries(prim.extensions?.KHR_draco_mesh_compression?.attributes ?? {})) {
        if (name.startsWith('_')) out[name] = id;
      }
    }
  }
  return out;
}

// docs/clients.md "loaders.gl": Draco decoded before EXT_mesh_features is read,
// and the generic attributes named.
function documentedOptions(json) {
  return {
    modules: { draco3d: require('draco3d') }, // the decoder from npm, not fetched at run time
    worker: false,
    gltf: { loadImages: false, excludeExtensions: { EXT_mesh_features: false } },
    draco: { extraAttributes: extraAttributes(json) },
  };
}

function contentUris(tile, out = []) {
  if (tile.content) out.push(tile.content.uri);
  for (const child of tile.children ?? []) contentUris(child, out);
  return out;
}

const arrayBufferOf = (buf) => buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength);

test('loaders.gl reads feature ids, surface tags and properties of every Helsinki tile as merian does', { skip }, async () => {
  assert.ok(existsSync(path.join(dir, 'tileset.json')), `no tileset.json in ${dir}`);
  const draco = await dracoDecoder();
  const uris = contentUris(JSON.parse(readFileSync(path.join(dir, 'tileset.json'), 'utf8')).root);
  assert.ok(uris.length > 0);
  let vertices = 0;
  for (const uri of uris) {
    const buf = readFileSync(path.join(dir, uri));
    const ours = parseGlb(buf, { draco, name: uri, requireDraco: true });
    assert.ok(ours.ok, ours.error);
    const c = ours.value;
    const gltf = await loaders.parse(arrayBufferOf(buf), loaders.GLTFLoader, documentedOptions(c.json));
    if (uri.startsWith('tiles/trees/')) {
      // tree tiles (docs/tile-format.md "Trees"): loaders.gl gives the prototypes and the
      // nodes' EXT_mesh_gpu_instancing; their vertices times the instances are merian's
      let n = 0;
      for (const node of gltf.json.nodes) {
        const inst = node.extensions?.EXT_mesh_gpu_instancing;
        assert.ok(inst, `${uri}: node without EXT_mesh_gpu_instancing`);
        n += (gltf.json.meshes[node.mesh].primitives[0].attributes.POSITION.value.length / 3) * c.json.accessors[inst.attributes.TRANSLATION].count;
      }
      assert.equal(n, c.vertexCount, `${uri}: prototype vertices × instances`);
      const table = gltf.json.extensions.EXT_structural_metadata.propertyTables[0];
      for (const [key, col] of Object.entries(table.properties)) {
        assert.deepEqual(rows(col.data), rows(c.propertyTable.properties[key]), `${uri}: column ${key}`);
      }
      vertices += c.vertexCount;
      continue;
    }
    const attrs = gltf.json.meshes[0].primitives[0].attributes;
    assert.ok(attrs._FEATURE_ID_0, `${uri}: loaders.gl has _FEATURE_ID_0 (${Object.keys(attrs)})`);
    assert.equal(attrs._FEATURE_ID_0.value.length, c.vertexCount, `${uri}: vertex count`);
    assert.deepEqual(Array.from(attrs._FEATURE_ID_0.value), Array.from(c.featureIds), `${uri}: feature ids`);
    assert.deepEqual(Array.from(attrs._FEATURE_ID_1.value), Array.from(c.surfaces), `${uri}: surface tags`);
    vertices += c.vertexCount;
    // Property columns: loaders.gl gives the columns in the table; a column left out
    // (all strings empty) it does not fill with the class default, as merian's reader does.
    const table = gltf.json.extensions.EXT_structural_metadata.propertyTables[0];
    assert.equal(table.count, c.propertyTable.count);
    for (const [key, col] of Object.entries(table.properties)) {
      // loaders.gl 4.5 takes a VECn variable-length array's arrayOffsets as component
      // offsets, where the spec (and the official validator's 3d-tiles-tools) count
      // elements: its entrances rows are cut wrong (docs/clients.md), so only their count is compared
      if (key === 'entrances') {
        assert.equal(col.data.length, c.propertyTable.properties[key].length, `${uri}: column ${key} rows`);
        continue;
      }
      assert.deepEqual(rows(col.data), rows(c.propertyTable.properties[key]), `${uri}: column ${key}`);
    }
    assert.ok('source_id' in table.properties && 'height' in table.properties, `${uri}: required columns`);
  }
  console.log(`# loaders.gl: ${uris.length} tiles, ${vertices} vertices, feature ids and properties as merian reads them`);
});

test('without the documented options loaders.gl misses _FEATURE_ID_0 (why docs/clients.md names them)', { skip }, async () => {
  const uri = contentUris(JSON.parse(readFileSync(path.join(dir, 'tileset.json'), 'utf8')).root)[0];
  const buf = readFileSync(path.join(dir, uri));
  // It reads EXT_mesh_features before Draco: the feature id accessor has no buffer view
  // yet, so it either reads the Draco bytes as ids or, where they are shorter than the
  // ids would be, fails its own assertion ("assert failed: gltf").
  let names;
  try {
    const gltf = await loaders.parse(arrayBufferOf(buf), loaders.GLTFLoader, { modules: { draco3d: require('draco3d') }, worker: false, gltf: { loadImages: false } });
    names = Object.keys(gltf.json.meshes[0].primitives[0].attributes);
  } catch (err) {
    assert.match(String(err && err.message), /assert failed: gltf/);
    return;
  }
  assert.ok(!names.includes('_FEATURE_ID_0'), `loaders.gl now names the Draco feature ids itself (${names}): the workaround may go`);
});
