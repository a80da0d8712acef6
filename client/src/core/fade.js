// Level transitions without popping (docs/rendering.md "Level transitions"): each
// drawn tile has a visibility that rises to 1 over `durationMs` while the selection
// draws it and falls to 0 after it leaves, the leaving tile still drawn meanwhile.
// A REPLACE parent and the children replacing it change in the same frames, so
// their visibilities sum to 1, and the shaders' screen-door test (signed fade:
// arriving tiles keep the pixels below v, leaving ones those at or above 1 - v)
// gives each pixel to exactly one of them (Semmo et al. 2012 blend levels of
// abstraction the same way, over time). No GL; the clock is the caller's.
export const DEFAULT_FADE_MS = 300;

export class Fader {
  constructor({ durationMs = DEFAULT_FADE_MS } = {}) {
    this.duration = durationMs;
    this.visibility = new Map(); // tile → visibility in (0, 1]
    this.last = null;
    this.active = false;
  }

  // drawn: tiles the selection draws now (ready ones); canDraw(tile): the tile's
  // content is still there (leaving tiles whose content was unloaded are dropped).
  // Returns [{tile, fade}]: the drawn tiles with fade in [0, 1], then the leaving
  // ones with fade in [-1, 0).
  update(drawn, now, canDraw = () => true) {
    const dt = this.last === null ? 0 : Math.max(0, now - this.last);
    this.last = now;
    const step = this.duration > 0 ? dt / this.duration : Infinity;
    const out = [];
    const current = new Set(drawn);
    let active = false;
    for (const tile of drawn) {
      const v = Math.min(1, (this.visibility.get(tile) ?? 0) + step);
      this.visibility.set(tile, v);
      if (v < 1) active = true;
      out.push({ tile, fade: v });
    }
    for (const [tile, was] of this.visibility) {
      if (current.has(tile)) continue;
      const v = was - step;
      if (v <= 0 || !canDraw(tile)) {
        this.visibility.delete(tile);
        continue;
      }
      this.visibility.set(tile, v);
      active = true;
      out.push({ tile, fade: -v });
    }
    this.active = active;
    return out;
  }

  // Forgets a tile (its content is gone).
  forget(tile) {
    this.visibility.delete(tile);
  }
}
