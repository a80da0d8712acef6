// Pointer and wheel events → controls (client/src/core/controls.js).
// left-drag pans, right-drag or ctrl/shift-drag orbits around the ground point
// under the cursor, wheel zooms toward the cursor, a click (no drag) picks.
import { pan, orbit, zoom, wheelFactor, dragToOrbit, groundPointUnder } from '../core/controls.js';

const CLICK_SLOP = 4; // px of movement still counted as a click

// groundZ(x, y): the ground's height (docs/tile-format.md "Ground"); the controls
// grab the horizontal plane at the ground under the eye, and setCamera keeps the eye above it.
export function attachInput(canvas, { getCamera, setCamera, onClick, viewport, groundZ = () => 0 }) {
  const under = (cam) => groundZ(cam.eye[0], cam.eye[1]);
  let drag = null;
  const pos = (e) => {
    const r = canvas.getBoundingClientRect();
    return { x: e.clientX - r.left, y: e.clientY - r.top };
  };
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    const p = pos(e);
    const mode = e.button === 2 || e.ctrlKey || e.shiftKey ? 'orbit' : e.button === 0 ? 'pan' : null;
    if (!mode) return;
    const cam = getCamera();
    drag = { mode, start: p, last: p, moved: false, pivot: mode === 'orbit' ? groundPointUnder(cam, p.x, p.y, viewport(), under(cam)) : null };
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const p = pos(e);
    if (Math.hypot(p.x - drag.start.x, p.y - drag.start.y) > CLICK_SLOP) drag.moved = true;
    if (!drag.moved) return;
    const cam = getCamera();
    if (drag.mode === 'pan') {
      setCamera(pan(cam, drag.last, p, viewport(), under(cam)));
    } else {
      const { dHeading, dPitch } = dragToOrbit(p.x - drag.last.x, p.y - drag.last.y, viewport());
      setCamera(orbit(cam, drag.pivot, dHeading, -dPitch, under(cam)));
    }
    drag.last = p;
  });
  const end = (e) => {
    if (!drag) return;
    const d = drag;
    drag = null;
    if (!d.moved && d.mode === 'pan' && e.type === 'pointerup') onClick(d.start.x, d.start.y);
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    const p = pos(e);
    const dy = e.deltaMode === 1 ? e.deltaY * 16 : e.deltaY;
    const cam = getCamera();
    setCamera(zoom(cam, p.x, p.y, viewport(), wheelFactor(dy), under(cam)));
  }, { passive: false });
}
