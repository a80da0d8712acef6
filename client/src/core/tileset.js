// 3D Tiles 1.1 tileset: tileset.json parsing, explicit tile load states,
// screen-space-error traversal (docs/rendering.md "Tile selection"), frustum
// culling, a bounded-concurrency request queue and an LRU cache of loaded tiles.
// No GL: content parsing and GL upload/disposal are callbacks. Failures are
// values and events, never exceptions escaping to the page.
import { ok, fail } from './result.js';
import { identity, fromArray, multiply, invert, frustumPlanes, Y_UP_TO_Z_UP } from './mat4.js';
import { orientedBox, distanceToBox, boxIntersectsFrustum, boxRadius } from './bounds.js';
import { LruCache } from './lru.js';

export const TileState = Object.freeze({
  UNLOADED: 'UNLOADED',
  QUEUED: 'QUEUED',
  LOADING: 'LOADING',
  PARSING: 'PARSING',
  LOADED: 'LOADED',
  FAILED: 'FAILED',
});

export const DEFAULT_MAX_SSE = 16;

// Fetches and validates tileset.json. Returns Result<Tileset>.
export async function loadTileset(url, options = {}) {
  const doFetch = options.fetch || globalThis.fetch;
  let absolute;
  try {
    absolute = new URL(url, options.baseUrl || (globalThis.location && globalThis.location.href)).href;
  } catch {
    return fail(`tileset ${url}: not a valid URL`);
  }
  let json;
  try {
    const res = await doFetch(absolute);
    if (!res.ok) return fail(`tileset ${url}: HTTP ${res.status}`);
    const text = await res.text();
    try {
      json = JSON.parse(text);
    } catch (err) {
      return fail(`tileset ${url}: tileset.json does not parse: ${err.message}`);
    }
  } catch (err) {
    return fail(`tileset ${url}: request failed: ${err && err.message ? err.message : err}`);
  }
  return createTileset(json, absolute, options);
}

// Builds a Tileset from parsed JSON. baseUrl: the tileset.json URL (content URIs
// are relative to it).
export function createTileset(json, baseUrl, options = {}) {
  try {
    return buildTileset(json, baseUrl, options);
  } catch (err) {
    return fail(`tileset ${baseUrl}: ${err && err.message ? err.message : err}`);
  }
}

function buildTileset(json, baseUrl, options) {
  const name = `tileset ${baseUrl}`;
  if (!json || typeof json !== 'object' || Array.isArray(json)) return fail(`${name}: not a JSON object`);
  if (!json.asset || typeof json.asset.version !== 'string') return fail(`${name}: asset.version missing`);
  if (!['1.0', '1.1'].includes(json.asset.version)) return fail(`${name}: asset.version ${json.asset.version} unsupported (1.0 or 1.1)`);
  if (!Number.isFinite(json.geometricError) || json.geometricError < 0) return fail(`${name}: geometricError missing or negative`);
  if (!json.root || typeof json.root !== 'object') return fail(`${name}: root tile missing`);
  const warnings = [];
  const required = json.extensionsRequired || [];
  if (required.length > 0) return fail(`${name}: required extension ${required[0]} is not supported`);

  // The root frame: root.transform maps it to ECEF; everything the renderer draws
  // is in the root frame (docs/tile-format.md "Frames").
  let rootTransform = identity();
  if (json.root.transform !== undefined) {
    rootTransform = fromArray(json.root.transform);
    if (!rootTransform) return fail(`${name}: root.transform must be 16 finite numbers`);
  }
  const rootInverse = invert(rootTransform);
  if (!rootInverse) return fail(`${name}: root.transform is not invertible`);

  const tiles = [];
  const build = (tj, parent, path) => {
    const what = `${name} tile ${path}`;
    if (!tj || typeof tj !== 'object') return fail(`${what}: not an object`);
    if (!Number.isFinite(tj.geometricError) || tj.geometricError < 0) return fail(`${what}: geometricError missing or negative`);
    let local = identity();
    if (parent && tj.transform !== undefined) {
      local = fromArray(tj.transform);
      if (!local) return fail(`${what}: transform must be 16 finite numbers`);
    }
    // Root frame coordinates: the root's own transform is the frame itself.
    const toRoot = parent ? multiply(parent.toRoot, local) : identity();
    const box = orientedBox(tj.boundingVolume, toRoot, rootInverse, what);
    if (!box.ok) return box;
    let refine = tj.refine !== undefined ? String(tj.refine).toUpperCase() : parent ? parent.refine : undefined;
    if (refine === undefined) {
      warnings.push(`${what}: root has no refine, using REPLACE`);
      refine = 'REPLACE';
    }
    if (refine !== 'ADD' && refine !== 'REPLACE') return fail(`${what}: refine ${tj.refine} is neither ADD nor REPLACE`);
    let contentUrl = null;
    let contentUri = null;
    if (tj.content !== undefined) {
      contentUri = tj.content.uri ?? tj.content.url; // url: 3D Tiles 1.0 pre-release name
      if (typeof contentUri !== 'string' || !contentUri) return fail(`${what}: content without uri`);
      try {
        contentUrl = new URL(contentUri, baseUrl).href;
      } catch {
        return fail(`${what}: content uri ${contentUri} is not a valid URL`);
      }
    }
    if (tj.contents !== undefined) warnings.push(`${what}: multiple contents are not supported, ignored`);
    const tile = {
      id: tiles.length,
      path,
      parent,
      children: [],
      depth: parent ? parent.depth + 1 : 0,
      geometricError: tj.geometricError,
      refine,
      toRoot,
      // model matrix for content: glTF y-up → tile frame → root frame.
      contentMatrix: multiply(toRoot, Y_UP_TO_Z_UP),
      box: box.value,
      contentUri,
      contentUrl,
      state: TileState.UNLOADED,
      content: null,
      error: null,
      byteLength: 0,
      lastSelectedFrame: -1,
      sse: 0,
      distance: 0,
    };
    tiles.push(tile);
    const children = tj.children ?? [];
    if (!Array.isArray(children)) return fail(`${what}: children is not an array`);
    for (let i = 0; i < children.length; i++) {
      const child = build(children[i], tile, `${path}/${i}`);
      if (!child.ok) return child;
      tile.children.push(child.value);
    }
    return ok(tile);
  };
  const root = build(json.root, null, 'root');
  if (!root.ok) return root;
  return ok(new Tileset(json, baseUrl, root.value, tiles, rootTransform, rootInverse, options), warnings);
}

export class Tileset {
  constructor(json, url, root, tiles, rootTransform, rootInverse, options) {
    this.json = json;
    this.url = url;
    this.root = root;
    this.tiles = tiles;
    this.rootTransform = rootTransform;
    this.rootInverse = rootInverse;
    this.geometricError = json.geometricError;
    // Called unbound: window.fetch throws "Illegal invocation" with another `this`.
    const f = options.fetch || ((...a) => globalThis.fetch(...a));
    this.fetch = (url) => f(url);
    this.parseContent = options.parseContent || (async (buffer) => ok({ byteLength: buffer.byteLength }));
    this.disposeContent = options.disposeContent || (() => {});
    this.maxConcurrent = options.maxConcurrent ?? 4;
    this.maxCachedTiles = options.maxCachedTiles ?? 512;
    this.maxCacheBytes = options.maxCacheBytes ?? 512 * 1024 * 1024;
    this.queue = [];
    this.inFlight = 0;
    this.frame = 0;
    this.selected = [];
    this.cache = new LruCache();
    this.cacheBytes = 0;
    this.listeners = new Map();
    this.stats = { requested: 0, loaded: 0, failed: 0, unloaded: 0, bytes: 0 };
    this.destroyed = false;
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

  // Selects tiles for one view and schedules their loading.
  // view: {eye: [x, y, z] root frame, clip: proj * view (root frame, column-major),
  //        viewportHeight (px), fovY (radians), maxSse (px, default 16)}
  // Returns {selected (tiles with content to draw), pending, failed, idle, visited}.
  update(view) {
    this.frame += 1;
    const frame = this.frame;
    const maxSse = view.maxSse ?? DEFAULT_MAX_SSE;
    const planes = view.clip ? frustumPlanes(view.clip) : null;
    const k = view.viewportHeight / (2 * Math.tan(view.fovY / 2));
    const selected = [];
    let visited = 0;
    const visit = (tile) => {
      if (planes && !boxIntersectsFrustum(tile.box, planes)) return;
      visited += 1;
      const d = distanceToBox(tile.box, view.eye);
      tile.distance = d;
      // sse = geometricError * viewportHeight / (2 d tan(fov/2)); inside the box → refine.
      tile.sse = d > 0 ? (tile.geometricError * k) / d : Infinity;
      const refine = tile.children.length > 0 && tile.sse > maxSse;
      if (tile.contentUrl) {
        if (!refine || tile.refine === 'ADD' || !this.childrenReady(tile, view, planes, maxSse, k)) select(tile);
      }
      if (refine) for (const child of tile.children) visit(child);
    };
    const select = (tile) => {
      tile.lastSelectedFrame = frame;
      selected.push(tile);
      if (tile.state === TileState.LOADED) this.cache.touch(tile.id);
    };
    visit(this.root);

    // Requests: newly selected unloaded tiles queue, by screen-space error (largest
    // first), then distance; queued tiles no longer selected are dropped.
    this.queue = this.queue.filter((t) => {
      if (t.lastSelectedFrame === frame) return true;
      t.state = TileState.UNLOADED;
      return false;
    });
    for (const t of selected) {
      if (t.state === TileState.UNLOADED) {
        t.state = TileState.QUEUED;
        this.queue.push(t);
      }
    }
    this.queue.sort((a, b) => b.sse - a.sse || a.distance - b.distance || a.id - b.id);
    this.pump();
    this.evict(frame);
    this.selected = selected;
    return this.status(visited);
  }

  // For REPLACE: children can replace the parent only when all their selected
  // contents are loaded (otherwise the parent stays drawn: no holes).
  childrenReady(tile, view, planes, maxSse, k) {
    const check = (t) => {
      if (planes && !boxIntersectsFrustum(t.box, planes)) return true;
      if (t.contentUrl && t.state !== TileState.LOADED && t.state !== TileState.FAILED) return false;
      if (!t.contentUrl) return t.children.length === 0 ? true : t.children.every(check);
      return true;
    };
    return tile.children.every(check);
  }

  status(visited = 0) {
    const sel = this.selected;
    const pending = sel.filter((t) => t.state !== TileState.LOADED && t.state !== TileState.FAILED).length;
    const failed = sel.filter((t) => t.state === TileState.FAILED).length;
    return { selected: sel, visited, pending, failed, idle: pending === 0, frame: this.frame };
  }

  // Tiles of the last selection that are ready to draw.
  drawable() {
    return this.selected.filter((t) => t.state === TileState.LOADED);
  }

  pump() {
    while (!this.destroyed && this.inFlight < this.maxConcurrent && this.queue.length > 0) {
      const tile = this.queue.shift();
      this.requestTile(tile);
    }
  }

  async requestTile(tile) {
    tile.state = TileState.LOADING;
    this.inFlight += 1;
    this.stats.requested += 1;
    this.emit('tilerequested', { tile });
    const what = `tile ${tile.contentUri}`;
    let result;
    try {
      if (/\.json(\?|$)/i.test(tile.contentUri)) {
        result = fail(`${what}: external tilesets are not supported`);
      } else {
        const res = await this.fetch(tile.contentUrl);
        if (!res.ok) {
          result = fail(`${what}: HTTP ${res.status}`);
        } else {
          const buffer = await res.arrayBuffer();
          if (this.destroyed) return;
          tile.state = TileState.PARSING;
          tile.byteLength = buffer.byteLength;
          result = await this.parseContent(buffer, tile);
          if (!result || typeof result.ok !== 'boolean') result = fail(`${what}: parser returned no result`);
          else if (!result.ok) result = fail(`${what}: ${result.error}`, result.warnings);
        }
      }
    } catch (err) {
      result = fail(`${what}: ${err && err.message ? err.message : err}`);
    } finally {
      this.inFlight -= 1;
    }
    if (this.destroyed) return;
    if (result.ok) {
      tile.state = TileState.LOADED;
      tile.content = result.value;
      tile.error = null;
      this.cache.touch(tile.id);
      this.cacheBytes += tile.byteLength;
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
    this.evict(this.frame);
    this.pump();
  }

  // LRU eviction of loaded tiles not selected in the current frame.
  evict(frame) {
    for (const id of [...this.cache.oldest()]) {
      if (this.cache.size <= this.maxCachedTiles && this.cacheBytes <= this.maxCacheBytes) break;
      const tile = this.tiles[id];
      if (tile.lastSelectedFrame === frame) continue;
      this.unloadTile(tile);
    }
  }

  unloadTile(tile) {
    if (tile.state !== TileState.LOADED) return;
    this.cache.delete(tile.id);
    this.cacheBytes -= tile.byteLength;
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
    this.queue = [];
    this.listeners.clear();
  }
}
