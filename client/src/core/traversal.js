// Tile selection for one view (docs/rendering.md "Tile selection"): depth-first
// from the root, frustum-culled, refined while the screen-space error exceeds
// maxSse. ADD draws a tile with its children; REPLACE keeps the parent until every
// visible child content is ready, so loading never opens holes. Pure: reads load
// states, writes only each visited tile's sse, distance and lastSelectedFrame.
import { frustumPlanes } from './mat4.js';
import { distanceToBox, boxIntersectsFrustum } from './bounds.js';
import { TileState } from './tile_state.js';

export const DEFAULT_MAX_SSE = 16;

// view: {eye: [x, y, z] root frame, clip: proj * view (root frame, column-major),
//        viewportHeight (px), fovY (radians), maxSse (px, default 16)}
// Returns {selected: tiles with content to draw, in traversal order, visited}.
export function selectTiles(root, view, frame) {
  const maxSse = view.maxSse ?? DEFAULT_MAX_SSE;
  const planes = view.clip ? frustumPlanes(view.clip) : null;
  // Pixels per metre of error at distance 1: viewportHeight / (2 tan(fov/2)).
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
      if (!refine || tile.refine === 'ADD' || !childrenReady(tile, planes)) {
        tile.lastSelectedFrame = frame;
        selected.push(tile);
      }
    }
    if (refine) for (const child of tile.children) visit(child);
  };
  visit(root);
  return { selected, visited };
}

// For REPLACE: children can replace the parent only when all their visible
// contents are loaded or failed (otherwise the parent stays drawn: no holes).
function childrenReady(tile, planes) {
  const check = (t) => {
    if (planes && !boxIntersectsFrustum(t.box, planes)) return true;
    if (t.contentUrl && t.state !== TileState.LOADED && t.state !== TileState.FAILED) return false;
    if (!t.contentUrl) return t.children.length === 0 ? true : t.children.every(check);
    return true;
  };
  return tile.children.every(check);
}
