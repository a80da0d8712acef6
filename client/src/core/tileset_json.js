// tileset.json (3D Tiles 1.1 §"Tileset JSON") → a tree of plain tile records in the
// root frame. Validation only: nothing here loads content or knows about views.
// Every defect is an error value naming the tile path and the reason.
import { ok, fail } from './result.js';
import { identity, fromArray, multiply, invert, Y_UP_TO_Z_UP } from './mat4.js';
import { orientedBox } from './bounds.js';
import { TileState } from './tile_state.js';

// Fetches tileset.json and parses it as JSON. Returns Result<{json, url}> with the
// absolute URL (content URIs are relative to it).
export async function fetchTilesetJson(url, options = {}) {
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
  return ok({ json, url: absolute });
}

// Returns Result<{root, tiles, rootTransform, rootInverse}>; tiles[i].id === i, in
// depth-first order. Never throws, whatever the JSON holds.
export function parseTilesetJson(json, baseUrl) {
  try {
    return parseTree(json, baseUrl);
  } catch (err) {
    return fail(`tileset ${baseUrl}: ${err && err.message ? err.message : err}`);
  }
}

function parseTree(json, baseUrl) {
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
  return ok({ root: root.value, tiles, rootTransform, rootInverse }, warnings);
}
