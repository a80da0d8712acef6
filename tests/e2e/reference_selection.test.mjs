// Tile selection parity: the OSMesa renderer (tileset.cpp via merian-render-bench
// --select) and the viewer's traversal (client/src/core/tileset.js, with the camera of
// client/src/core/camera.js) pick the same tiles for the same camera — the reference
// pictures can only agree if they do (docs/rendering.md "Tile selection").
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { createTileset } from '../../client/src/core/tileset.js';
import { cameraFromGeodetic } from '../../client/src/core/camera.js';
import { buildDir, helsinkiTileset, repoRoot } from '../support/paths.mjs';
import { REFERENCE_VIEWS } from './reference_view.mjs';

const bench = path.join(buildDir, 'server', 'src', 'render', 'merian-render-bench');
const dir = helsinkiTileset();
const skip = (!existsSync(bench) && `not built: ${bench}`) || (!existsSync(path.join(dir, 'tileset.json')) && `no tileset at ${dir}`);

// Views that exercise refinement and culling: the reference views, far away (the
// root is not refined), straight down over one corner, low and looking sideways, and
// a huge max_sse (nothing refined, nothing drawn).
const VIEWS = [
  ...REFERENCE_VIEWS.map((v) => ({ ...v.camera, w: v.width, h: v.height, maxSse: 16 })),
  { lon: 24.9443, lat: 60.1000, height: 20000, heading: 0, pitch: -20, fov: 45, w: 512, h: 512, maxSse: 16 },
  { lon: 24.9400, lat: 60.1660, height: 300, heading: 0, pitch: -90, fov: 45, w: 300, h: 300, maxSse: 16 },
  { lon: 24.9443, lat: 60.1716, height: 120, heading: 135, pitch: -10, fov: 60, w: 640, h: 360, maxSse: 16 },
  { lon: 24.9443, lat: 60.1626, height: 600, heading: 10, pitch: -35, fov: 45, w: 512, h: 512, maxSse: 1e4 },
];

const tmp = mkdtempSync(path.join(tmpdir(), 'merian-selection-'));
after(() => rmSync(tmp, { recursive: true, force: true }));

// The bench takes max_sse from its style, as the thumbnail endpoint does.
function styleFile(maxSse) {
  const style = JSON.parse(readFileSync(path.join(repoRoot, 'config', 'styles', 'default.json'), 'utf8'));
  style.max_sse = maxSse;
  const file = path.join(tmp, `style-${maxSse}.json`);
  writeFileSync(file, JSON.stringify(style));
  return file;
}

test('C++ and JS traversal select the same tiles', { skip }, () => {
  const json = JSON.parse(readFileSync(path.join(dir, 'tileset.json'), 'utf8'));
  const base = pathToFileURL(path.join(dir, 'tileset.json')).href;
  const sets = new Set();
  for (const v of VIEWS) {
    const made = createTileset(json, base, { fetch: () => new Promise(() => {}) }); // never loads: selection only
    assert.ok(made.ok, made.error);
    const ts = made.value;
    const cam = cameraFromGeodetic(v, ts.rootTransform, v.w, v.h);
    const status = ts.update({ eye: cam.eye, clip: cam.clip, viewportHeight: v.h, fovY: (v.fov * Math.PI) / 180, maxSse: v.maxSse });
    const js = status.selected.map((t) => t.contentUri).sort();
    const args = ['--tileset', dir, '--select', '--size', `${v.w}x${v.h}`, '--style', styleFile(v.maxSse),
      ...['lon', 'lat', 'height', 'heading', 'pitch', 'fov'].flatMap((k) => [`--${k}`, String(v[k])])];
    const cpp = JSON.parse(execFileSync(bench, args, { encoding: 'utf8' })).selected.sort();
    assert.deepEqual(cpp, js, `view ${JSON.stringify(v)}`);
    sets.add(js.join(','));
  }
  assert.ok(sets.size >= 3, `the views exercise different selections: ${[...sets].join(' | ')}`);
});
