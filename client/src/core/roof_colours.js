// Thematic roof colours (docs/rendering.md "Roof colours"): per vertex RGBA8,
// the feature's roof_colour property (docs/tile-format.md, "#rrggbb") on the
// vertices tagged roof (_FEATURE_ID_1 = 2), alpha 255; elsewhere 0. The gbuffer
// pass mixes it into the base colour by the style's thematic.roof_colour.
// server/src/render/tile_mesh.cpp computes the same for OSMesa.

const ROOF = 2;

// "#rrggbb" → [r, g, b] bytes, or null.
export function parseHexColour(s) {
  return typeof s === 'string' && /^#[0-9a-fA-F]{6}$/.test(s)
    ? [1, 3, 5].map((i) => parseInt(s.slice(i, i + 2), 16))
    : null;
}

// content: parseGlb's value. Returns a Uint8Array of 4 bytes per vertex, or null
// when the tile has no surface tags, feature ids or roof_colour property.
export function roofColourAttribute(content) {
  const colours = content.propertyTable && content.propertyTable.properties && content.propertyTable.properties.roof_colour;
  const { surfaces, featureIds } = content;
  if (!colours || !surfaces || !featureIds) return null;
  const byFeature = colours.map(parseHexColour);
  const out = new Uint8Array(4 * surfaces.length);
  for (let i = 0; i < surfaces.length; i++) {
    const c = surfaces[i] === ROOF ? byFeature[Math.round(featureIds[i])] : null;
    if (!c) continue;
    out.set(c, 4 * i);
    out[4 * i + 3] = 255;
  }
  return out;
}
