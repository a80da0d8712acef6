// A 3D Tiles 1.1 tileset in the viewer: the tile tree (tileset_json.js), selection
// per view (traversal.js), the request queue (priority_queue.js), content loading
// (tile_loader.js) and the LRU cache (tile_cache.js), tied together with events.
// No GL: content parsing and GL upload/disposal are callbacks. Failures are values
// and events, never exceptions escaping to the page.
import { ok, fail } from './result.js';
import { boxRadius } from './bounds.js';
import { TileState } from './tile_state.js';
import { fetchTilesetJson, parseTilesetJson } from './tileset_json.js';
import { selectTiles, DEFAULT_MAX_SSE } from './traversal.js';
import { PriorityQueue } from './priority_queue.js';
import { TileCache } from './tile_cache.js';
import { loadTileContent } from './tile_loader.js';

export { TileState, DEFAULT_MAX_SSE };

// Fetches and validates tileset.json. Returns Result<Tileset>.
export async function loadTileset(url, options = {}) {
  const fetched = await fetchTilesetJson(url, options);
  if (!fetched.ok) return fetched;
  return createTileset(fetched.value.json, fetched.value.url, options);
}

// Builds a Tileset from parsed JSON. baseUrl: the tileset.json URL (content URIs
// are relative to it).
export function createTileset(json, baseUrl, options = {}) {
  const tree = parseTilesetJson(json, baseUrl);
  if (!tree.ok) return tree;
  try {
    return ok(new Tileset(json, baseUrl, tree.value, options), tree.warnings);
  } catch (err) {
    return fail(`tileset ${baseUrl}: ${err && err.message ? err.message : err}`);
  }
}

// Request order: largest screen-space error first, then nearest, then tree order.
const byPriority = (a, b) => b.sse - a.sse || a.distance - b.distance || a.id - b.id;

export class Tileset {
  constructor(json, url, { root, tiles, rootTransform, rootInverse }, options) {
    this.json = json;
    this.url = url;
    this.root = root;
    this.tiles = tiles;
    this.rootTransform = rootTransform;
    this.rootInverse = rootInverse;
    this.geometricError = json.geometricError;
    // Called unbound: window.fetch throws "Illegal invocation" with another `this`.
    const f = options.fetch || ((...a) => globalThis.fetch(...a));
    this.fetch = (u) => f(u);
    this.parseContent = options.parseContent || (async (buffer) => ok({ byteLength: buffer.byteLength }));
    this.disposeContent = options.disposeContent || (() => {});
    this.queue = new PriorityQueue({ maxJobs: options.maxConcurrent ?? 4, compare: byPriority });
    this.cache = new TileCache({ maxTiles: options.maxCachedTiles, maxBytes: options.maxCacheBytes });
    this.frame = 0;
    this.selected = [];
    this.requested = [];
    this.listeners = new Map();
    this.stats = { requested: 0, loaded: 0, failed: 0, unloaded: 0, bytes: 0 };
    this.destroyed = false;
  }

  get cacheBytes() {
    return this.cache.bytes;
  }

  on(event, fn) {
    if (!this.listeners.has(event)) this.listeners.set(event, new Set());
    this.listeners.get(event).add(fn);
    return () => this.listeners.get(event).delete(fn);
  }

  emit(event, detail) {
    for (const fn of this.listeners.get(event) || []) {
      try {
        fn(detail);
      } catch (err) {
        // A listener's bug must not break loading; report it as an event.
        if (event !== 'error') this.emit('error', { error: `listener for ${event}: ${err && err.message ? err.message : err}` });
      }
    }
  }

  // Root bounding box (root frame) with its radius, for framing a default camera.
  rootBounds() {
    return { ...this.root.box, radius: boxRadius(this.root.box) };
  }

  // Selects tiles for one view (see traversal.js for `view`) and schedules the
  // loading of the requested ones. Returns {selected (tiles with content to draw),
  // requested, pending, failed, idle (every requested tile loaded or failed: the
  // selection is the view's final one), visited, frame}.
  update(view) {
    this.frame += 1;
    const frame = this.frame;
    const { selected, requested, visited } = selectTiles(this.root, view, frame);
    for (const t of requested) if (t.state === TileState.LOADED) this.cache.touch(t);

    // Queued tiles no longer requested go back to UNLOADED; newly requested ones queue.
    for (const t of this.queue.retain((q) => q.lastSelectedFrame === frame)) t.state = TileState.UNLOADED;
    for (const t of requested) {
      if (t.state === TileState.UNLOADED) {
        t.state = TileState.QUEUED;
        this.queue.add(t);
      }
    }
    this.queue.sort();
    this.pump();
    this.cache.evict(frame, (t) => this.unloadTile(t));
    this.selected = selected;
    this.requested = requested;
    return this.status(visited);
  }

  status(visited = 0) {
    const sel = this.selected;
    const req = this.requested;
    const pending = req.filter((t) => t.state !== TileState.LOADED && t.state !== TileState.FAILED).length;
    const failed = sel.filter((t) => t.state === TileState.FAILED).length;
    return { selected: sel, requested: req, visited, pending, failed, idle: pending === 0, frame: this.frame };
  }

  // Tiles of the last selection that are ready to draw.
  drawable() {
    return this.selected.filter((t) => t.state === TileState.LOADED);
  }

  pump() {
    if (this.destroyed) return;
    for (let tile = this.queue.next(); tile; tile = this.destroyed ? undefined : this.queue.next()) this.requestTile(tile);
  }

  async requestTile(tile) {
    tile.state = TileState.LOADING;
    this.stats.requested += 1;
    this.emit('tilerequested', { tile });
    const result = await loadTileContent(tile, {
      fetch: this.fetch,
      parseContent: this.parseContent,
      destroyed: () => this.destroyed,
    });
    this.queue.done();
    if (this.destroyed || result === null) return;
    if (result.ok) {
      tile.state = TileState.LOADED;
      tile.content = result.value;
      tile.error = null;
      this.cache.add(tile);
      this.stats.loaded += 1;
      this.stats.bytes += tile.byteLength;
      this.emit('tileloaded', { tile, warnings: result.warnings });
    } else {
      tile.state = TileState.FAILED;
      tile.content = null;
      tile.error = result.error;
      this.stats.failed += 1;
      this.emit('tilefailed', { tile, error: result.error });
    }
    this.emit('change', { tile });
    this.cache.evict(this.frame, (t) => this.unloadTile(t));
    this.pump();
  }

  unloadTile(tile) {
    if (tile.state !== TileState.LOADED) return;
    this.cache.remove(tile);
    try {
      this.disposeContent(tile);
    } catch (err) {
      this.emit('error', { error: `dispose ${tile.contentUri}: ${err && err.message ? err.message : err}` });
    }
    tile.content = null;
    tile.state = TileState.UNLOADED;
    this.stats.unloaded += 1;
    this.emit('tileunloaded', { tile });
  }

  destroy() {
    for (const t of this.tiles) this.unloadTile(t);
    this.destroyed = true;
    this.queue.clear();
    this.listeners.clear();
  }
}
