// The ground of a tileset (docs/tile-format.md "Ground", "Terrain tiles"): the
// plane z = 0 of the root frame, or the DEM's ground the tiler wrote as
// tileset.json `extras.merian_ground` — bilinear between its nodes and continued
// at its border, as tiler/src/model/ground.cpp ground_height. The camera
// controls read it so that the eye never dives under the ground. No GL, no DOM.
import { MIN_EYE_HEIGHT } from './controls.js';

export const PLANE = Object.freeze({ flat: true, heightAt: () => 0 });

// Result-style: {ok: true, value: ground} (the plane when the tileset has none),
// or {ok: false, error} naming what is wrong with extras.merian_ground.
export function groundOf(tilesetJson) {
  const g = tilesetJson && tilesetJson.extras && tilesetJson.extras.merian_ground;
  if (g === undefined) return { ok: true, value: PLANE };
  const bad = (why) => ({ ok: false, error: `tileset.json extras.merian_ground: ${why}` });
  for (const k of ['x0', 'y0', 'spacing']) if (!Number.isFinite(g[k])) return bad(`${k} is not a number`);
  if (!(g.spacing > 0)) return bad('spacing must be positive');
  if (!Number.isInteger(g.nx) || !Number.isInteger(g.ny) || g.nx < 1 || g.ny < 1) return bad('nx and ny must be positive integers');
  if (!Array.isArray(g.heights) || g.heights.length !== g.nx * g.ny) return bad(`heights must hold nx × ny = ${g.nx * g.ny} numbers`);
  if (!g.heights.every(Number.isFinite)) return bad('heights must be numbers');
  const { x0, y0, spacing, nx, ny } = g;
  const h = Float64Array.from(g.heights);
  const node = (i, j) => h[Math.min(j, ny - 1) * nx + Math.min(i, nx - 1)];
  const heightAt = (x, y) => {
    const u = Math.min(Math.max((x - x0) / spacing, 0), nx - 1);
    const v = Math.min(Math.max((y - y0) / spacing, 0), ny - 1);
    const i = Math.min(Math.floor(u), Math.max(0, nx - 2)), j = Math.min(Math.floor(v), Math.max(0, ny - 2));
    const fu = nx > 1 ? u - i : 0, fv = ny > 1 ? v - j : 0;
    return (node(i, j) * (1 - fu) + node(i + 1, j) * fu) * (1 - fv) + (node(i, j + 1) * (1 - fu) + node(i + 1, j + 1) * fu) * fv;
  };
  return { ok: true, value: { flat: false, heightAt } };
}

// The camera with its eye at least MIN_EYE_HEIGHT above the ground under it
// (a camera set below the terrain is lifted, heading and pitch kept). The plane
// leaves cameras as they are, as before there was terrain.
export function keepAboveGround(cam, ground) {
  if (ground.flat) return cam;
  const min = ground.heightAt(cam.eye[0], cam.eye[1]) + MIN_EYE_HEIGHT;
  if (cam.eye[2] >= min) return cam;
  return { ...cam, eye: [cam.eye[0], cam.eye[1], min] };
}
