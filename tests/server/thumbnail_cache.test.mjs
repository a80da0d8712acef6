// Thumbnail validators and the render cache: the ETag is a hash of the canonical
// request (not of the PNG), so a 304 is answered without rendering, even by a
// freshly started server; repeated requests come from the bounded render cache.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { startServer } from '../support/server.mjs';
import { helsinkiTileset } from '../support/paths.mjs';
import { get } from './http-helpers.mjs';
import { tilesetOrigin } from '../support/tileset_origin.mjs';

const helsinki = helsinkiTileset();
const have = existsSync(path.join(helsinki, 'tileset.json'));


async function counters(srv) {
  const text = (await get(`${srv.url}/metrics`)).body.toString();
  const v = (name) => Number(new RegExp(`^${name} (\\S+)$`, 'm').exec(text)?.[1]);
  return { hits: v('merian_thumbnail_cache_hits_total'), misses: v('merian_thumbnail_cache_misses_total'),
    notModified: v('merian_thumbnail_not_modified_total') };
}

test('ETag from the canonical request: 304 without a render, repeats from the cache', async (t) => {
  if (!have) {
    if (process.env.MERIAN_HELSINKI_TILESET) assert.fail(`no tileset at ${helsinki}`);
    return t.skip('no Helsinki tileset');
  }
  const { lon, lat } = tilesetOrigin(helsinki);
  const q = `/thumbnail.png?tileset=helsinki&lon=${lon}&lat=${lat}&height=900&pitch=-50&w=128&h=96`;
  let srv = await startServer({ tilesets: { helsinki } });
  let etag;
  try {
    const first = await get(srv.url + q);
    assert.equal(first.status, 200);
    etag = first.headers.etag;
    assert.match(etag, /^"t-[0-9a-f]{16}"$/);
    assert.deepEqual(await counters(srv), { hits: 0, misses: 1, notModified: 0 });
    const again = await get(srv.url + q);
    assert.ok(again.body.equals(first.body));
    assert.equal(again.headers.etag, etag);
    assert.deepEqual(await counters(srv), { hits: 1, misses: 1, notModified: 0 });
    // The same view asked differently (parameter order, number spelling) is the same request.
    const reordered = await get(`${srv.url}/thumbnail.png?h=96&w=128&pitch=-50.0&height=9e2&lat=${lat}&lon=${lon}&tileset=helsinki`);
    assert.equal(reordered.headers.etag, etag);
    const other = await get(srv.url + q + '&heading=30');
    assert.notEqual(other.headers.etag, etag);
  } finally {
    await srv.stop();
  }
  srv = await startServer({ tilesets: { helsinki }, args: ['--thumbnail-cache-mb', '0'] });
  try {
    const nm = await get(srv.url + q, { 'If-None-Match': etag });
    assert.equal(nm.status, 304);
    assert.equal(nm.body.length, 0);
    assert.deepEqual(await counters(srv), { hits: 0, misses: 0, notModified: 1 }, 'answered without rendering');
  } finally {
    await srv.stop();
  }
});
