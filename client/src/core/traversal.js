// Tile selection for one view (docs/rendering.md "Tile selection"), the rule
// server/src/render/tileset.cpp runs too (tests/data/selection/cases.json):
// depth-first from the root, frustum-culled, refined while the screen-space error
// exceeds maxSse. ADD draws a tile with its children. REPLACE draws the children
// instead of the tile once everything they would draw is ready (loaded or
// failed); until then the tile stays drawn, and the children are requested
// without being drawn, so a level and its children are never both drawn and
// loading never opens holes (3D Tiles 1.1 §"Refinement"); zooming out onto a
// REPLACE tile not loaded yet, its ready children stand in for it. Pure: reads load
// states, writes only each visited tile's sse, distance and lastSelectedFrame.
import { frustumPlanes } from './mat4.js';
import { distanceToBox, boxIntersectsFrustum } from './bounds.js';
import { TileState } from './tile_state.js';

export const DEFAULT_MAX_SSE = 16;

const isReady = (t) => t.state === TileState.LOADED || t.state === TileState.FAILED;

// view: {eye: [x, y, z] root frame, clip: proj * view (root frame, column-major),
//        viewportHeight (px), fovY (radians), maxSse (px, default 16)}
// Returns {selected: tiles with content the view draws (an unready one is a hole
// being filled), requested: tiles with content to load (selected ones plus the
// children a REPLACE tile waits for), both in traversal order, visited}.
export function selectTiles(root, view, frame, ready = isReady) {
  const maxSse = view.maxSse ?? DEFAULT_MAX_SSE;
  const planes = view.clip ? frustumPlanes(view.clip) : null;
  // Pixels per metre of error at distance 1: viewportHeight / (2 tan(fov/2)).
  const k = view.viewportHeight / (2 * Math.tan(view.fovY / 2));
  let visited = 0;
  // Appends what `tile`'s subtree draws and requests; true when all it draws is ready.
  const visit = (tile, draw, request) => {
    if (planes && !boxIntersectsFrustum(tile.box, planes)) return true;
    visited += 1;
    const d = distanceToBox(tile.box, view.eye);
    tile.distance = d;
    // sse = geometricError * viewportHeight / (2 d tan(fov/2)); inside the box → refine.
    tile.sse = d > 0 ? (tile.geometricError * k) / d : Infinity;
    const refine = tile.children.length > 0 && tile.sse > maxSse;
    const own = tile.contentUrl !== null;
    if (!refine && own && tile.refine === 'REPLACE' && tile.children.length > 0 && !ready(tile)) {
      // Zooming out onto a tile not loaded yet: its children, if all of them in view
      // are ready, stand in for it (nothing of theirs is requested).
      const standIns = tile.children.filter((c) => !planes || boxIntersectsFrustum(c.box, planes));
      const usable = standIns.every((c) => c.contentUrl !== null && ready(c));
      draw.push(...(usable ? standIns : [tile]));
      request.push(tile);
      return false;
    }
    if (!refine || tile.refine === 'ADD') {
      let allReady = true;
      if (own) {
        draw.push(tile);
        request.push(tile);
        allReady = ready(tile);
      }
      if (refine) for (const child of tile.children) allReady = visit(child, draw, request) && allReady;
      return allReady;
    }
    const subDraw = [], subRequest = [];
    let subReady = true;
    for (const child of tile.children) subReady = visit(child, subDraw, subRequest) && subReady;
    if (!own || subReady) {
      draw.push(...subDraw);
      request.push(...subRequest);
      return subReady;
    }
    // The children are not ready: the tile stands in for them while they load.
    // If the tile itself is not ready either, whatever the children have is
    // better than nothing.
    request.push(tile, ...subRequest);
    if (ready(tile)) {
      draw.push(tile);
      return true;
    }
    draw.push(...subDraw);
    return false;
  };
  const selected = [], requested = [];
  visit(root, selected, requested);
  for (const t of requested) t.lastSelectedFrame = frame;
  return { selected, requested, visited };
}
