#!/usr/bin/env node
// Feature-style cost (docs/styling.md): evaluation per feature in both runners and the
// frame time with a thematic style against the default, on the Helsinki tileset.
//   JS:     client/src/style/feature_attributes.js over every tile (decoded once)
//   C++:    merian-render-bench --style-eval (feature_attributes.cpp, the same work)
//   frames: merian-render-bench with each style at 512×512 (OSMesa, meshes cached)
// Writes <build>/bench/style.json.   node scripts/bench/style.mjs [--rounds N]
// Env: MERIAN_BUILD_DIR, MERIAN_HELSINKI_TILESET (tests/support/paths.mjs).
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { buildDir, helsinkiTileset, repoRoot } from '../../tests/support/paths.mjs';
import { REFERENCE_CAMERA } from '../../tests/e2e/reference_view.mjs';
import { loadTileset } from '../../client/src/core/tileset.js';
import { parseGlb } from '../../client/src/core/glb.js';
import { dracoDecoder } from '../../tests/client/helpers/glb_builder.mjs';
import { makeFileFetch } from '../../tests/client/helpers/file_fetch.mjs';
import { compileFeatureStyle } from '../../client/src/style/feature_style.js';
import { featureAttributes } from '../../client/src/style/feature_attributes.js';
import { cameraArgs, median, renderBench, requireTileset, writeBenchJson } from './support.mjs';

const rounds = Number(process.argv[process.argv.indexOf('--rounds') + 1]) || 5;
const bench = renderBench();
const tileset = requireTileset(helsinkiTileset());
const styleFile = (n) => path.join(repoRoot, 'config/styles', `${n}.json`);

const ts = await loadTileset(pathToFileURL(path.join(path.resolve(tileset), 'tileset.json')).href, { fetch: makeFileFetch() });
if (!ts.ok) throw new Error(ts.error);
const draco = await dracoDecoder();
const contents = ts.value.tiles.filter((t) => t.contentUrl).map((t) => {
  const g = parseGlb(readFileSync(new URL(t.contentUrl)), { draco, name: t.contentUri, requireDraco: true });
  if (!g.ok) throw new Error(g.error);
  return g.value;
});
const features = contents.reduce((s, c) => s + c.featureCount, 0);
const vertices = contents.reduce((s, c) => s + c.positions.length / 3, 0);

const cam = REFERENCE_CAMERA;
const camArgs = cameraArgs(cam);
const results = [];
for (const name of ['by-use', 'landmarks', 'planning', 'default']) {
  const style = JSON.parse(readFileSync(styleFile(name), 'utf8'));
  const compiled = compileFeatureStyle(style.features, style.name).style;
  const ms = [];
  for (let r = 0; r < rounds; r++) {
    const t0 = performance.now();
    for (const c of contents) featureAttributes(c, compiled);
    ms.push(performance.now() - t0);
  }
  const js = median(ms);
  const cpp = JSON.parse(execFileSync(bench, ['--tileset', tileset, '--style', styleFile(name), '--style-eval', '--frames', String(rounds)], { encoding: 'utf8' }));
  const frame = JSON.parse(execFileSync(bench, ['--tileset', tileset, '--style', styleFile(name), ...camArgs, '--size', '512x512', '--frames', String(rounds)], { encoding: 'utf8' }));
  results.push({
    style: name, features, vertices,
    js_us_per_feature: (1000 * js) / features, cpp_us_per_feature: cpp.us_per_feature,
    js_ms_all_tiles: js, cpp_ms_all_tiles: cpp.median_ms,
    osmesa_ms_per_frame_512: frame.results[0].median_ms_rgba,
  });
}
// the default palette without its roof rule: no feature style at all
const plain = JSON.parse(readFileSync(styleFile('default'), 'utf8'));
delete plain.features;
const plainFile = path.join(buildDir, 'bench', 'style-none.json');
mkdirSync(path.dirname(plainFile), { recursive: true });
writeFileSync(plainFile, JSON.stringify(plain));
const none = JSON.parse(execFileSync(bench, ['--tileset', tileset, '--style', plainFile, ...camArgs, '--size', '512x512', '--frames', String(rounds)], { encoding: 'utf8' }));
const out = { tileset, rounds, camera: cam, no_feature_style_osmesa_ms_per_frame_512: none.results[0].median_ms_rgba, results };
writeBenchJson('style', out);
console.log(JSON.stringify(out, null, 2));
