// WGS84 (NIMA TR8350.2) geodetic ↔ ECEF, for turning the controls' root-frame
// eye back into {lon, lat, height} (the viewer URL and window.merianViewer.camera).
const A = 6378137.0;
const F = 1 / 298.257223563;
const E2 = F * (2 - F);
const B = A * (1 - F);
const EP2 = (A * A - B * B) / (B * B);
const DEG = Math.PI / 180;

// Degrees, metres → ECEF metres.
export function geodeticToEcefDeg(lon, lat, h) {
  const la = lat * DEG, lo = lon * DEG;
  const sl = Math.sin(la), cl = Math.cos(la);
  const n = A / Math.sqrt(1 - E2 * sl * sl);
  return [(n + h) * cl * Math.cos(lo), (n + h) * cl * Math.sin(lo), (n * (1 - E2) + h) * sl];
}

// ECEF metres → {lon, lat (degrees), height (metres)}: Bowring's start value plus
// Newton refinement; sub-millimetre for points near the surface.
export function ecefToGeodeticDeg(p) {
  const [x, y, z] = p;
  const r = Math.hypot(x, y);
  const lon = Math.atan2(y, x);
  if (r < 1e-9) return { lon: lon / DEG, lat: z >= 0 ? 90 : -90, height: Math.abs(z) - B };
  const th = Math.atan2(z * A, r * B);
  let lat = Math.atan2(z + EP2 * B * Math.sin(th) ** 3, r - E2 * A * Math.cos(th) ** 3);
  let h = 0;
  for (let i = 0; i < 3; i++) {
    const sl = Math.sin(lat);
    const n = A / Math.sqrt(1 - E2 * sl * sl);
    h = r / Math.cos(lat) - n;
    lat = Math.atan2(z, r * (1 - (E2 * n) / (n + h)));
  }
  const sl = Math.sin(lat);
  const n = A / Math.sqrt(1 - E2 * sl * sl);
  h = Math.abs(lat) < Math.PI / 4 ? r / Math.cos(lat) - n : z / sl - n * (1 - E2);
  return { lon: lon / DEG, lat: lat / DEG, height: h };
}
