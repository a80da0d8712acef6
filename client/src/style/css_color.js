// CSS colour strings for color() (3D Tiles Styling "Color": "a CSS color string";
// CSS Color 3: keywords, #rgb, #rgba, #rrggbb, #rrggbbaa, rgb()/rgba() with numbers
// or percentages, hsl()/hsla()). css_colors.json is the keyword table both runners
// read (server/src/render/css_color.cpp embeds it at build time).
import CSS_COLORS from './css_colors.json' with { type: 'json' };

export function hslToRgb(h, s, l) {
  // CSS Color 3 §4.2.4 HSL → RGB; h, s, l in [0, 1]
  const hue = (m1, m2, t) => {
    if (t < 0) t += 1;
    if (t > 1) t -= 1;
    if (t * 6 < 1) return m1 + (m2 - m1) * t * 6;
    if (t * 2 < 1) return m2;
    if (t * 3 < 2) return m1 + (m2 - m1) * (2 / 3 - t) * 6;
    return m1;
  };
  const m2 = l <= 0.5 ? l * (s + 1) : l + s - l * s;
  const m1 = l * 2 - m2;
  return [hue(m1, m2, h + 1 / 3), hue(m1, m2, h), hue(m1, m2, h - 1 / 3)];
}

const NUM = '[+-]?(?:\\d+\\.?\\d*|\\.\\d+)';
const FUNC = new RegExp(`^(rgba?|hsla?)\\(\\s*(${NUM})(%?)\\s*,\\s*(${NUM})(%?)\\s*,\\s*(${NUM})(%?)\\s*(?:,\\s*(${NUM})\\s*)?\\)$`);
const clamp01 = (x) => Math.min(1, Math.max(0, x));

// → [r, g, b, a] in [0, 1], or null when s is no CSS colour.
export function parseCssColor(s) {
  const t = s.trim().toLowerCase();
  if (t === 'transparent') return [0, 0, 0, 0];
  const hex = Object.hasOwn(CSS_COLORS, t) ? CSS_COLORS[t] : t;
  let m = /^#([0-9a-f]{3,4}|[0-9a-f]{6}|[0-9a-f]{8})$/.exec(hex);
  if (m) {
    const h = m[1];
    const short = h.length <= 4;
    const n = short ? h.length : h.length / 2;
    const out = [0, 0, 0, 1];
    for (let i = 0; i < n; i++) {
      const byte = short ? parseInt(h[i] + h[i], 16) : parseInt(h.slice(2 * i, 2 * i + 2), 16);
      out[i] = byte / 255;
    }
    return out;
  }
  m = FUNC.exec(t);
  if (!m) return null;
  const [, fn, a, pa, b, pb, c, pc, alpha] = m;
  if ((fn === 'rgb' || fn === 'hsl') !== (alpha === undefined)) return null;
  const al = alpha === undefined ? 1 : clamp01(Number(alpha));
  if (fn[0] === 'r') {
    const ch = (v, pct) => clamp01(pct ? Number(v) / 100 : Number(v) / 255);
    return [ch(a, pa), ch(b, pb), ch(c, pc), al];
  }
  if (pa || !pb || !pc) return null;
  const h = (((Number(a) % 360) + 360) % 360) / 360;
  return [...hslToRgb(h, clamp01(Number(b) / 100), clamp01(Number(c) / 100)), al];
}
