// Tile selection against the case file both runners run (tests/data/selection/cases.json,
// docs/rendering.md "Tile selection"); tests/server/render_selection_cases.test.cpp runs
// the same cases through server/src/render/tileset.cpp.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { readFileSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import { parseTilesetJson } from '../../client/src/core/tileset_json.js';
import { selectTiles } from '../../client/src/core/traversal.js';
import { TileState } from '../../client/src/core/tile_state.js';
import { cameraAt } from '../../client/src/core/camera.js';
import { repoRoot } from '../support/paths.mjs';

const dir = path.join(repoRoot, 'tests', 'data', 'selection');
const { cases, broken } = JSON.parse(readFileSync(path.join(dir, 'cases.json'), 'utf8'));

function parse(fixture) {
  const file = path.join(dir, fixture, 'tileset.json');
  return parseTilesetJson(JSON.parse(readFileSync(file, 'utf8')), pathToFileURL(file).href);
}

for (const c of cases) {
  test(`selection: ${c.name}`, () => {
    const tree = parse(c.fixture);
    assert.ok(tree.ok, tree.error);
    const loaded = c.loaded ? new Set(c.loaded) : null;
    const failed = new Set(c.failed ?? []);
    for (const t of tree.value.tiles) {
      if (!t.contentUri) continue;
      if (failed.has(t.contentUri)) t.state = TileState.FAILED;
      else if (!loaded || loaded.has(t.contentUri)) t.state = TileState.LOADED;
    }
    const cam = cameraAt(c.camera, c.camera.width, c.camera.height);
    const view = { eye: cam.eye, clip: cam.clip, viewportHeight: cam.height, fovY: (cam.fov * Math.PI) / 180, maxSse: c.max_sse };
    const s = selectTiles(tree.value.root, view, 1);
    assert.deepEqual(s.selected.map((t) => t.contentUri), c.selected, 'selected');
    assert.deepEqual(s.requested.map((t) => t.contentUri), c.requested, 'requested');
  });
}

for (const b of broken) {
  test(`selection, broken tileset: ${b.name}`, () => {
    const tree = parse(b.fixture);
    assert.equal(tree.ok, false);
    assert.ok(tree.error.includes(b.error), tree.error);
  });
}
