// 3DTilesRendererJS (npm 3d-tiles-renderer over three.js) as a third-party client
// of our tiles in headless Chromium: the Helsinki tileset loads without failures,
// draws, and a raycast pick at known screen points (tests/support/pick_points.mjs)
// gives, through its EXT_mesh_features / EXT_structural_metadata plugins, the
// building merian's viewer picks there. Draco through three's DRACOLoader.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { launchBrowser, collectPageErrors } from '../support/browser.mjs';
import { startServer } from '../support/server.mjs';
import { repoRoot, serverBin } from '../support/paths.mjs';
import { PICK_CAMERA, cameraQuery, viewerPickPoints } from '../support/pick_points.mjs';

const modules = path.join(repoRoot, 'node_modules');
const helsinki = process.env.MERIAN_HELSINKI_TILESET;
const W = 800, H = 600;
const skip = !existsSync(serverBin) ? `merian-server not built (${serverBin})`
  : !existsSync(path.join(modules, '3d-tiles-renderer', 'build', 'index.js')) ? 'npm 3d-tiles-renderer not installed'
    : !helsinki ? 'MERIAN_HELSINKI_TILESET is not set' : false;

let server;
let browser;
before(async () => {
  if (skip) return;
  server = await startServer({
    tilesets: { helsinki },
    mounts: { '/three': path.join(modules, 'three'), '/3dtr': path.join(modules, '3d-tiles-renderer') },
  });
  browser = await launchBrowser({ viewport: { width: W, height: H } });
});
after(async () => {
  if (browser) await browser.close();
  if (server) await server.stop();
});

// The page: three.js and 3DTilesRendererJS as ES modules from the server, the
// camera of merian's viewer (eye at lon/lat/height, heading and pitch in the
// tileset's root ENU frame, whose axes are the columns of root.transform).
const PAGE = `<!doctype html><html><head><meta charset="utf-8">
<script type="importmap">{"imports": {"three": "/three/build/three.module.js", "three/addons/": "/three/examples/jsm/"}}</script>
<style>html,body{margin:0;overflow:hidden}canvas{display:block}</style></head><body>
<script type="module">
import * as THREE from 'three';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';
import { TilesRenderer } from '/3dtr/build/index.js';
import { GLTFExtensionsPlugin } from '/3dtr/build/index.plugins.js';

window.start = async (tilesetUrl, cam) => {
  const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(${W}, ${H});
  renderer.setClearColor(0xffffff, 1);
  document.body.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 2.5));
  const camera = new THREE.PerspectiveCamera(cam.fov, ${W} / ${H}, 1, 1e5);
  const root = (await (await fetch(tilesetUrl)).json()).root.transform;
  const col = (i) => new THREE.Vector3(root[4 * i], root[4 * i + 1], root[4 * i + 2]);
  const [east, north, up] = [col(0), col(1), col(2)];
  // WGS84 geodetic → ECEF.
  const a = 6378137, f = 1 / 298.257223563, e2 = f * (2 - f);
  const lat = cam.lat * Math.PI / 180, lon = cam.lon * Math.PI / 180;
  const n = a / Math.sqrt(1 - e2 * Math.sin(lat) ** 2);
  camera.position.set((n + cam.height) * Math.cos(lat) * Math.cos(lon), (n + cam.height) * Math.cos(lat) * Math.sin(lon), (n * (1 - e2) + cam.height) * Math.sin(lat));
  const h = cam.heading * Math.PI / 180, p = cam.pitch * Math.PI / 180;
  const forward = east.clone().multiplyScalar(Math.sin(h) * Math.cos(p)).addScaledVector(north, Math.cos(h) * Math.cos(p)).addScaledVector(up, Math.sin(p));
  const right = forward.clone().cross(up).normalize();
  camera.up.copy(right.clone().cross(forward));
  camera.lookAt(camera.position.clone().add(forward));
  camera.updateMatrixWorld();

  const tiles = new TilesRenderer(tilesetUrl);
  const draco = new DRACOLoader().setDecoderPath('/three/examples/jsm/libs/draco/gltf/');
  tiles.registerPlugin(new GLTFExtensionsPlugin({ dracoLoader: draco }));
  const failures = [];
  tiles.addEventListener('load-error', (e) => failures.push(String(e.url) + ': ' + (e.error && e.error.message)));
  let models = 0;
  tiles.addEventListener('load-model', () => { models += 1; });
  tiles.setCamera(camera);
  tiles.setResolutionFromRenderer(camera, renderer);
  scene.add(tiles.group);
  const t0 = performance.now();
  let frames = 0;
  while (performance.now() - t0 < 120000) {
    camera.updateMatrixWorld();
    tiles.update();
    renderer.render(scene, camera);
    frames += 1;
    if (frames > 5 && tiles.loadProgress === 1 && models > 0) break;
    await new Promise((r) => setTimeout(r, 25));
  }
  for (let i = 0; i < 3; i++) { tiles.update(); renderer.render(scene, camera); }
  window.pick = (x, y) => {
    const ray = new THREE.Raycaster();
    ray.setFromCamera(new THREE.Vector2((x / ${W}) * 2 - 1, -(y / ${H}) * 2 + 1), camera);
    const hit = ray.intersectObject(tiles.group, true).find((i) => i.object.userData.meshFeatures);
    if (!hit) return null;
    const features = hit.object.userData.meshFeatures;
    const ids = features.getFeatures(hit.faceIndex, hit.barycoord ?? new THREE.Vector3(1, 0, 0));
    // The first feature id set is the building (docs/tile-format.md); the second, the
    // surface tags, has no property table.
    const info = features.getFeatureInfo();
    const set = info.findIndex((f) => f.propertyTable !== undefined && f.propertyTable !== null);
    if (set < 0) return null;
    return hit.object.userData.structuralMetadata.getPropertyTableData([info[set].propertyTable], [ids[set]])[0];
  };
  const gl = renderer.getContext();
  const px = new Uint8Array(${W} * ${H} * 4);
  gl.readPixels(0, 0, ${W}, ${H}, gl.RGBA, gl.UNSIGNED_BYTE, px);
  let drawn = 0;
  for (let i = 0; i < px.length; i += 4) if (px[i] + px[i + 1] + px[i + 2] < 3 * 250) drawn += 1;
  return { failures, models, frames, ms: performance.now() - t0, progress: tiles.loadProgress, drawn: drawn / (${W} * ${H}) };
};
window.ready = true;
</script></body></html>`;

test('3DTilesRendererJS loads and draws Helsinki and picks the building merian picks', { skip, timeout: 400000 }, async () => {
  const ours = await browser.newPage();
  let points;
  try {
    await ours.goto(`${server.url}/?tileset=helsinki&${cameraQuery(PICK_CAMERA)}&w=${W}&h=${H}`);
    points = await viewerPickPoints(ours, { width: W, height: H });
  } finally {
    await ours.close();
  }
  assert.ok(points.length >= 12, `${points.length} known points (need ≥ 12)`);

  const page = await browser.newPage();
  const errors = collectPageErrors(page);
  try {
    const pageUrl = `${server.url}/__3dtr_check.html`;
    await page.route(pageUrl, (route) => route.fulfill({ status: 200, contentType: 'text/html', body: PAGE }));
    await page.goto(pageUrl);
    await page.waitForFunction(() => window.ready === true, null, { timeout: 60000 });
    const r = await page.evaluate(([url, cam]) => window.start(url, cam), ['/tilesets/helsinki/tileset.json', PICK_CAMERA]);
    assert.deepEqual(r.failures, [], 'no tile failures');
    assert.equal(r.progress, 1, `every requested tile loaded (${r.frames} frames)`);
    assert.ok(r.models > 0, 'tiles loaded as models');
    assert.ok(r.drawn > 0.1, `buildings cover ${(100 * r.drawn).toFixed(1)} % of the canvas (need > 10 %)`);
    const theirs = await page.evaluate((pts) => pts.map((p) => window.pick(p.x, p.y)), points);
    const wrong = points.map((p, i) => ({ ...p, theirs: theirs[i] && theirs[i].source_id })).filter((p) => p.theirs !== p.source_id);
    assert.deepEqual(wrong, [], `3DTilesRendererJS picks the same building at all ${points.length} points`);
    // Properties come through its metadata plugin: height as merian reads it.
    for (const [i, p] of points.entries()) assert.ok(Math.abs(theirs[i].height - p.height) < 1e-3, `${p.source_id}: height ${theirs[i].height} vs ${p.height}`);
    const relevant = errors.filter((e) => !/net::ERR_|Failed to load resource/.test(e));
    assert.deepEqual(relevant, [], 'no page errors');
    console.log(`# 3DTilesRendererJS: ${r.models} tiles in ${r.ms.toFixed(0)} ms, ${(100 * r.drawn).toFixed(1)} % drawn, ${points.length} picks agree with merian's viewer`);
  } finally {
    await page.close();
  }
});
