// Every .glb of the Helsinki tileset passes the Khronos glTF validator with no
// errors, and tileset.json is structurally valid 3D Tiles 1.1 (asset.version,
// geometricError, boundingVolume on every tile, content URIs that exist).
// The tileset directory comes from MERIAN_HELSINKI_TILESET (the test script
// tiles data/osm/Helsinki.osm.pbf into it first).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import validator from 'gltf-validator';

const dir = process.env.MERIAN_HELSINKI_TILESET;
const skip = dir ? false : 'MERIAN_HELSINKI_TILESET is not set (directory of the tiled Helsinki extract)';

function contentUris(tile, out = []) {
  if (tile.content) out.push(tile.content.uri);
  for (const child of tile.children ?? []) contentUris(child, out);
  return out;
}

test('tileset.json is structurally valid 3D Tiles 1.1', { skip }, () => {
  const tileset = JSON.parse(readFileSync(join(dir, 'tileset.json'), 'utf8'));
  assert.equal(tileset.asset?.version, '1.1');
  assert.equal(typeof tileset.geometricError, 'number');
  assert.ok(tileset.geometricError >= 0);
  assert.ok(!tileset.extensionsRequired || tileset.extensionsRequired.length === 0);
  assert.ok(Array.isArray(tileset.root.transform) && tileset.root.transform.length === 16);
  let tiles = 0;
  const walk = (tile, parentError) => {
    ++tiles;
    assert.equal(typeof tile.geometricError, 'number');
    assert.ok(tile.geometricError >= 0 && tile.geometricError <= parentError, 'geometricError grows towards the root');
    const box = tile.boundingVolume?.box;
    assert.ok(Array.isArray(box) && box.length === 12, 'boundingVolume.box with 12 numbers');
    assert.ok(box.every(Number.isFinite));
    assert.ok(['ADD', 'REPLACE'].includes(tile.refine ?? 'ADD'));
    if (tile.transform) assert.equal(tile.transform.length, 16);
    if (tile.content) {
      assert.ok(!tile.content.uri.startsWith('/') && !tile.content.uri.includes('..'));
      assert.ok(existsSync(join(dir, tile.content.uri)), `${tile.content.uri} exists`);
    }
    for (const child of tile.children ?? []) walk(child, tile.geometricError);
  };
  walk(tileset.root, tileset.geometricError);
  assert.ok(tiles > 0);
});

test('every tile passes the glTF validator with 0 errors', { skip }, async () => {
  const tileset = JSON.parse(readFileSync(join(dir, 'tileset.json'), 'utf8'));
  const uris = contentUris(tileset.root);
  assert.ok(uris.length > 0);
  for (const uri of uris) {
    const path = resolve(dir, uri);
    const report = await validator.validateBytes(new Uint8Array(readFileSync(path)), {
      uri,
      maxIssues: 100,
      // a .glb carries everything; anything external is a broken reference
      externalResourceFunction: (ref) => Promise.resolve(new Uint8Array(readFileSync(resolve(dirname(path), decodeURIComponent(ref))))),
    });
    const errors = report.issues.messages.filter((m) => m.severity === 0);
    assert.equal(report.issues.numErrors, 0, `${uri}: ${JSON.stringify(errors.slice(0, 5))}`);
    assert.equal(report.info?.version, '2.0');
  }
});
