// Explicit façade level of detail (Döllner & Buchholz, "Non-Photorealism in 3D
// Geovirtual Environments", §6.5: details are left out, not blurred), chosen per
// building on the CPU from the screen size of one floor: 2 windows (and doors),
// 1 floor bands, 0 a plain wall. A building changes level only when its floor's
// size crosses a threshold by the hysteresis band (× 1 ± h), so a camera moving
// about a threshold does not make it shimmer; the level last drawn is the state
// (the drawable's facadeState.levels). Without one (the OSMesa runner's single frames,
// a tile's first frame) the thresholds themselves decide.
// server/src/render/facade_lod.cpp is the twin; docs/rendering.md "Façades".

export const FACADE_LEVELS = Object.freeze({ plain: 0, bands: 1, windows: 2 });
// features per vec4 of the packed uniform: 8 levels of 2 bits in each float (exact to 2^24)
export const FACADE_LOD_VEC4 = 64;
export const FACADE_LOD_MAX = FACADE_LOD_VEC4 * 4 * 8;

// One building's level from its floor's size on screen (px).
export function facadeLevel(px, { windowPx, bandPx, hysteresis }, previous = -1) {
  let level = 0;
  for (const [k, t] of [[1, bandPx], [2, windowPx]]) {
    const need = previous < 0 ? t : previous >= k ? t * (1 - hysteresis) : t * (1 + hysteresis);
    if (px >= need) level = k;
    else break;
  }
  return level;
}

// The camera's eye in a drawable's mesh frame: model is rigid (column-major).
export function eyeInMesh(model, eye) {
  const d = [eye[0] - model[12], eye[1] - model[13], eye[2] - model[14]];
  return [0, 1, 2].map((c) => model[4 * c] * d[0] + model[4 * c + 1] * d[1] + model[4 * c + 2] * d[2]);
}

// The screen size (px) of each building's floor: its floor height at the distance of
// the nearest point of its box (at least 1 m), focalPx = projection[1][1] × height / 2.
export function floorPixels(features, eye, focalPx) {
  const n = features.length / 7;
  const px = new Float64Array(n);
  for (let f = 0; f < n; f++) {
    const o = 7 * f;
    let d2 = 0;
    for (let c = 0; c < 3; c++) {
      const q = Math.min(Math.max(eye[c], features[o + c]), features[o + 3 + c]) - eye[c];
      d2 += q * q;
    }
    px[f] = (features[o + 6] * focalPx) / Math.max(1, Math.sqrt(d2));
  }
  return px;
}

// Levels of every building (Uint8Array), given the previous ones (or null).
export function facadeLevels(features, eye, focalPx, settings, previous = null) {
  const px = floorPixels(features, eye, focalPx);
  const out = new Uint8Array(px.length);
  for (let f = 0; f < px.length; f++) {
    out[f] = features[7 * f + 6] > 0 ? facadeLevel(px[f], settings, previous && f < previous.length ? previous[f] : -1) : 0;
  }
  return out;
}

// The levels as the vec4[64] uniform u_facade_lod: 8 levels of 2 bits per float;
// features beyond FACADE_LOD_MAX are plain.
export function packFacadeLevels(levels) {
  const out = new Float32Array(4 * FACADE_LOD_VEC4);
  for (let f = 0; f < Math.min(levels.length, FACADE_LOD_MAX); f++) out[f >> 3] += levels[f] * 2 ** (2 * (f & 7));
  return out;
}
