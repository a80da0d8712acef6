// The two runners on a synthetic scene (no tiler, no viewer): client/src/gl in
// headless Chromium (tests/e2e/reference_page) and OSMesa (merian-render-bench
// --boxes) draw the same boxes from the same camera; pixelmatch threshold 0.1 with
// anti-aliased pixels counted, ≤ 1 % differing pixels.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import pixelmatch from 'pixelmatch';
import { startServer } from '../support/server.mjs';
import { launchBrowser, collectPageErrors } from '../support/browser.mjs';
import { buildDir, repoRoot } from '../support/paths.mjs';

const bench = path.join(buildDir, 'server', 'src', 'render', 'merian-render-bench');

for (const style of ['default', 'strokes']) test(`WebGL2 runner and OSMesa runner draw the same boxes (${style})`, { skip: !existsSync(bench) && `not built: ${bench}`, timeout: 120000 }, async () => {
  const outDir = path.join(buildDir, 'test-output', 'reference', style === 'default' ? 'boxes' : `boxes-${style}`);
  mkdirSync(outDir, { recursive: true });
  execFileSync(bench, ['--boxes', path.join(outDir, 'osmesa.png'), '--size', '320x240', '--style', path.join(repoRoot, 'config', 'styles', `${style}.json`)]);
  const osmesa = PNG.sync.read(readFileSync(path.join(outDir, 'osmesa.png')));
  const server = await startServer({ mounts: { '/reference': path.join(repoRoot, 'tests', 'e2e', 'reference_page') } });
  const context = await launchBrowser({ viewport: { width: 400, height: 300 }, deviceScaleFactor: 1 });
  try {
    const page = await context.newPage();
    const errors = collectPageErrors(page);
    await page.goto(`${server.url}/reference/index.html?style=${style}`);
    await page.waitForFunction(() => window.boxDone || window.boxError, null, { timeout: 60000 });
    assert.equal(await page.evaluate(() => window.boxError ?? null), null);
    const dataUrl = await page.evaluate(() => document.getElementById('c').toDataURL('image/png'));
    const webgl = PNG.sync.read(Buffer.from(dataUrl.split(',')[1], 'base64'));
    const { width: W, height: H } = webgl;
    assert.deepEqual([W, H, osmesa.width, osmesa.height], [320, 240, 320, 240]);
    const diff = new PNG({ width: W, height: H });
    const differing = pixelmatch(webgl.data, osmesa.data, diff.data, W, H, { threshold: 0.1, includeAA: true });
    writeFileSync(path.join(outDir, 'webgl.png'), PNG.sync.write(webgl));
    writeFileSync(path.join(outDir, 'diff.png'), PNG.sync.write(diff));
    console.log(`reference boxes: ${differing} of ${W * H} pixels differ (${((100 * differing) / (W * H)).toFixed(3)} %)`);
    // Picking: the box drawn last (id 4, feature 4) is right of centre; the top-left corner is sky.
    const picks = await page.evaluate(() => [window.boxPick(2, 2), window.boxPick(225, 80)]);
    assert.equal(picks[0], null, 'background pick');
    assert.deepEqual(picks[1], { drawableId: 4, featureId: 4 });
    // Not blank: the boxes' tones cover a good part of the picture.
    const corner = [...osmesa.data.subarray(0, 3)];
    let other = 0;
    for (let i = 0; i < osmesa.data.length; i += 4) {
      if (Math.abs(osmesa.data[i] - corner[0]) + Math.abs(osmesa.data[i + 1] - corner[1]) + Math.abs(osmesa.data[i + 2] - corner[2]) > 30) other++;
    }
    assert.ok(other / (W * H) > 0.08, `only ${other} box pixels`);
    const bad = await page.evaluate(() => window.boxErrors);
    assert.match(bad.style ?? '', /style\.tones\.thresholds/);
    assert.match(bad.target ?? '', /unknown target 'no_such_target'/);
    assert.match(bad.shader ?? '', /shader compose\.frag/);
    assert.deepEqual(errors, []);
    assert.ok(differing / (W * H) <= 0.01, `${differing} pixels differ`);
  } finally {
    await context.close();
    await server.stop();
  }
});
