// What a feature style gives a tile's vertices (docs/styling.md "In the passes"), computed
// at tile load from the tile's property table, one evaluation per feature:
//   location 3, RGBA8 normalized: the style colour — roofColor on vertices tagged roof
//     (_FEATURE_ID_1 = 2) where it is set, else color; rgb replaces the palette's base
//     colour by alpha (0 keeps the palette). Unset: zeros.
//   location 4, RGBA8 normalized: x = show (255 shown, 0 hidden); y, z, w = 0.
// server/src/render/feature_attributes.cpp computes the same bytes for OSMesa.
import { evaluateFeature } from './feature_style.js';

const ROOF = 2;
const byte = (x) => Math.floor(Math.min(1, Math.max(0, x)) * 255 + 0.5);

// content: parseGlb's value; compiled: compileFeatureStyle(...).style.
// → {colours: Uint8Array(4n), flags: Uint8Array(4n), errors: [first failure of each kind]}.
export function featureAttributes(content, compiled) {
  const n = content.positions.length / 3;
  const fids = content.featureIds;
  const props = (content.propertyTable && content.propertyTable.properties) || {};
  const colours = new Uint8Array(4 * n);
  const flags = new Uint8Array(4 * n);
  const errors = [];
  const perFeature = new Map();
  const valuesOf = (f) => {
    if (!perFeature.has(f)) {
      const r = evaluateFeature(compiled, (name) => (props[name] ? props[name][f] : undefined));
      if (r.error) {
        if (errors.length === 0) errors.push(`feature ${f}: ${r.error}`);
        perFeature.set(f, {});
      } else {
        perFeature.set(f, r);
      }
    }
    return perFeature.get(f);
  };
  for (let i = 0; i < n; i++) {
    const v = valuesOf(fids ? Math.round(fids[i]) : 0);
    const roof = content.surfaces && content.surfaces[i] === ROOF;
    const c = (roof && v.roofColor) || v.color;
    if (c) for (let k = 0; k < 4; k++) colours[4 * i + k] = byte(c.vec[k]);
    flags[4 * i] = v.show === false ? 0 : 255;
  }
  return { colours, flags, errors };
}
