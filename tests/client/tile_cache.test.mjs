// client/src/core/tile_cache.js: least-recently-used eviction under a count and a
// byte budget, never of tiles selected in the current frame.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { TileCache } from '../../client/src/core/tile_cache.js';

const tile = (id, byteLength, lastSelectedFrame = 0) => ({ id, byteLength, lastSelectedFrame });

function evictAll(cache, frame) {
  const gone = [];
  cache.evict(frame, (t) => { gone.push(t.id); cache.remove(t); });
  return gone;
}

test('over the tile count, the least recently used tiles go first', () => {
  const cache = new TileCache({ maxTiles: 2, maxBytes: 1e9 });
  const [a, b, c] = [tile(0, 10), tile(1, 10), tile(2, 10)];
  cache.add(a);
  cache.add(b);
  cache.add(c);
  cache.touch(a); // b is now the oldest
  assert.deepEqual(evictAll(cache, 1), [1]);
  assert.equal(cache.size, 2);
  assert.equal(cache.bytes, 20);
});

test('over the byte budget, eviction stops as soon as the cache fits', () => {
  const cache = new TileCache({ maxTiles: 100, maxBytes: 250 });
  for (let i = 0; i < 4; i++) cache.add(tile(i, 100));
  assert.ok(cache.overBudget());
  assert.deepEqual(evictAll(cache, 1), [0, 1]);
  assert.equal(cache.bytes, 200);
  assert.ok(!cache.overBudget());
});

test('tiles selected in the current frame stay, even over budget', () => {
  const cache = new TileCache({ maxTiles: 1, maxBytes: 1e9 });
  cache.add(tile(0, 1, 7));
  cache.add(tile(1, 1, 7));
  cache.add(tile(2, 1, 6));
  assert.deepEqual(evictAll(cache, 7), [2]);
  assert.equal(cache.size, 2, 'both selected tiles are kept');
});
