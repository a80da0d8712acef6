// Loaded tile contents under a count and a byte budget, evicted least recently
// used first; tiles selected in the current frame are never evicted.
import { LruCache } from './lru.js';

export class TileCache {
  constructor({ maxTiles = 512, maxBytes = 512 * 1024 * 1024 } = {}) {
    this.maxTiles = maxTiles;
    this.maxBytes = maxBytes;
    this.lru = new LruCache();
    this.bytes = 0;
  }

  get size() {
    return this.lru.size;
  }

  // A tile's content arrived: it counts against the budget and is the most recent.
  add(tile) {
    this.lru.touch(tile);
    this.bytes += tile.byteLength;
  }

  // A loaded tile was drawn: it becomes the most recently used.
  touch(tile) {
    this.lru.touch(tile);
  }

  remove(tile) {
    this.lru.delete(tile);
    this.bytes -= tile.byteLength;
  }

  overBudget() {
    return this.lru.size > this.maxTiles || this.bytes > this.maxBytes;
  }

  // Calls unload(tile) on the least recently used tiles not selected in `frame`
  // until the cache is within budget; unload must remove() the tile.
  evict(frame, unload) {
    for (const tile of [...this.lru.oldest()]) {
      if (!this.overBudget()) break;
      if (tile.lastSelectedFrame === frame) continue;
      unload(tile);
    }
  }
}
