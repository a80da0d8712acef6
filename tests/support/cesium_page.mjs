// CesiumJS in headless Chromium as a client of tiles served by merian-server: a
// bare Cesium Viewer (no Ion, no imagery, no terrain, no globe, no sky, no MSAA,
// no FXAA), shared by the CesiumJS tests and the frame-time benchmark.
import path from 'node:path';
import { collectPageErrors } from './browser.mjs';
import { repoRoot } from './paths.mjs';
import { horizontalFov } from './pick_points.mjs';

export const cesiumDir = path.join(repoRoot, 'node_modules', 'cesium', 'Build', 'Cesium');

// The page: a bare Cesium Viewer without Ion or imagery, preserveDrawingBuffer so
// the test can read pixels; the default render loop is off (we call viewer.render()).
const pageHtml = (width, height) => `<!doctype html><html><head><meta charset="utf-8">
<script>window.CESIUM_BASE_URL = '/cesium/';</script>
<script src="/cesium/Cesium.js"></script>
<link rel="stylesheet" href="/cesium/Widgets/widgets.css">
<style>html,body,#c{margin:0;width:${width}px;height:${height}px;overflow:hidden}</style></head>
<body><div id="c"></div><script>
const viewer = new Cesium.Viewer('c', {
  baseLayer: false, baseLayerPicker: false, geocoder: false, homeButton: false,
  sceneModePicker: false, navigationHelpButton: false, animation: false, timeline: false,
  fullscreenButton: false, infoBox: false, selectionIndicator: false,
  terrainProvider: new Cesium.EllipsoidTerrainProvider(), globe: false, skyBox: false,
  skyAtmosphere: false, useDefaultRenderLoop: false, requestRenderMode: false,
  contextOptions: { webgl: { preserveDrawingBuffer: true, antialias: false } },
});
viewer.scene.backgroundColor = Cesium.Color.WHITE;
viewer.scene.fxaa = false;
viewer.scene.postProcessStages.fxaa.enabled = false;
window.viewer = viewer;
</script></body></html>`;

// Opens /tilesets/NAME/ of `server` in CesiumJS on a new page of `browser`, at
// width × height CSS pixels, and renders until every tile is loaded. camera:
// {lon, lat, height, heading, pitch, fov (vertical, degrees)} as merian's viewer
// takes it; without one, the whole tileset from 45° above. window.viewer and
// window.ts are the Cesium Viewer and the Cesium3DTileset.
export async function openCesium({ browser, server, name, camera = null, width = 800, height = 600 }) {
  const page = await browser.newPage();
  const errors = collectPageErrors(page);
  // No Ion, imagery or terrain: every request stays on our server.
  const foreign = [];
  page.on('request', (req) => { if (!req.url().startsWith(server.url) && !req.url().startsWith('data:') && !req.url().startsWith('blob:')) foreign.push(req.url()); });
  const pageUrl = `${server.url}/__cesium_check.html`;
  await page.route(pageUrl, (route) => route.fulfill({ status: 200, contentType: 'text/html', body: pageHtml(width, height) }));
  await page.goto(pageUrl);
  await page.waitForFunction(() => window.viewer !== undefined, null, { timeout: 60000 });
  const result = await page.evaluate(async ([tilesetUrl, camera]) => {
    const failures = [];
    const loaded = [];
    const samples = [];
    const ts = await Cesium.Cesium3DTileset.fromUrl(tilesetUrl, { showOutline: true, outlineColor: Cesium.Color.BLACK, maximumScreenSpaceError: 16 });
    ts.tileFailed.addEventListener((e) => failures.push(`${e.url}: ${e.message}`));
    ts.tileLoad.addEventListener((tile) => loaded.push(tile.content.url));
    ts.tileVisible.addEventListener((tile) => {
      const c = tile.content;
      if (samples.length < 10 && c.featuresLength > 0 && !samples.some((s) => s.url === c.url)) {
        const f = c.getFeature(0);
        samples.push({ url: c.url, features: c.featuresLength, ids: f.getPropertyIds(), source_id: f.getProperty('source_id'), building: f.getProperty('building'), height: f.getProperty('height') });
      }
    });
    viewer.scene.primitives.add(ts);
    if (camera) {
      viewer.camera.frustum.fov = camera.horizontalFov;
      viewer.camera.setView({
        destination: Cesium.Cartesian3.fromDegrees(camera.lon, camera.lat, camera.height),
        orientation: { heading: Cesium.Math.toRadians(camera.heading), pitch: Cesium.Math.toRadians(camera.pitch), roll: 0 },
      });
    } else {
      const bs = ts.boundingSphere;
      viewer.camera.viewBoundingSphere(bs, new Cesium.HeadingPitchRange(0, Cesium.Math.toRadians(-45), bs.radius * 1.0));
      viewer.camera.lookAtTransform(Cesium.Matrix4.IDENTITY);
    }
    const t0 = performance.now();
    let frames = 0;
    while (performance.now() - t0 < 120000) {
      viewer.render();
      frames += 1;
      if (ts.tilesLoaded && frames > 5) break;
      await new Promise((r) => setTimeout(r, 25));
    }
    for (let i = 0; i < 3; i++) viewer.render();
    window.ts = ts;
    return { tilesLoaded: ts.tilesLoaded, failures, loaded: [...new Set(loaded)], samples, frames, ms: performance.now() - t0 };
  }, [`/tilesets/${name}/tileset.json`, camera && { ...camera, horizontalFov: horizontalFov(camera.fov, width, height) }]);
  return { page, errors, result: { ...result, foreign } };
}
