// The root frame's origin of a tiled dataset: lon/lat of the root transform's ECEF
// translation (docs/tile-format.md "Frames"), for cameras placed over a tileset.
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { ecefToGeodeticDeg } from '../../client/src/core/geodesy.js';

export function tilesetOrigin(dir) {
  const m = JSON.parse(readFileSync(path.join(dir, 'tileset.json'), 'utf8')).root.transform;
  const { lon, lat } = ecefToGeodeticDeg([m[12], m[13], m[14]]);
  return { lon, lat };
}
