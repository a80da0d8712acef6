// Known screen points for comparing third-party clients' picking with merian's
// viewer: the viewer opens a camera, and a grid of pixels is picked with
// window.merianViewer.pick. A point is kept only where the pixels `margin` px
// around it pick the same building, so a client whose camera differs by a pixel
// or two must still hit it.
export const PICK_CAMERA = { lon: 24.9443, lat: 60.1626, height: 600, heading: 10, pitch: -35, fov: 45 };

// Camera as viewer URL parameters.
export function cameraQuery(cam) {
  return ['lon', 'lat', 'height', 'heading', 'pitch', 'fov'].map((k) => `${k}=${cam[k]}`).join('&');
}

// Horizontal field of view (radians) of a vertical `fov` (degrees) at width × height:
// CesiumJS's PerspectiveFrustum.fov is the horizontal one when width > height.
export function horizontalFov(fovDeg, width, height) {
  return 2 * Math.atan(Math.tan((fovDeg * Math.PI) / 360) * (width / height));
}

// [{x, y, source_id, height}] in CSS pixels of the viewer's canvas (which must
// sit at the page's top left, sized width × height).
export async function viewerPickPoints(page, { width, height, step = 40, margin = 5, limit = 40 }) {
  await page.evaluate(() => window.merianViewer.whenIdle());
  return page.evaluate(({ width, height, step, margin, limit }) => {
    const id = (x, y) => window.merianViewer.pick(x, y)?.properties ?? null;
    const out = [];
    for (let y = step / 2; y < height; y += step) {
      for (let x = step / 2; x < width; x += step) {
        const p = id(x, y);
        if (!p) continue;
        const around = [[-margin, -margin], [margin, -margin], [-margin, margin], [margin, margin], [0, margin], [margin, 0], [0, -margin], [-margin, 0]];
        if (around.every(([dx, dy]) => id(x + dx, y + dy)?.source_id === p.source_id)) out.push({ x, y, source_id: p.source_id, height: p.height });
      }
    }
    // Spread over the picture: every k-th point when there are more than `limit`.
    const k = Math.max(1, Math.ceil(out.length / limit));
    return out.filter((_, i) => i % k === 0);
  }, { width, height, step, margin, limit });
}
