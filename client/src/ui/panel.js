// The style panel: tone count (2/3), tone colours, edge strength, light azimuth /
// elevation, stylized strokes (stroke_controls.js). Edits a copy of the style and
// calls onChange(style) with it.
// Light direction convention: the style's light.direction is a root-frame vector
// (x east, y north, z up) pointing toward the light; azimuth is clockwise from north.

import { sunDirectionEnu, sunPosition } from '../core/sun.js';
import { addStrokeControls } from './stroke_controls.js';

const DEG = Math.PI / 180;

// The thumbnail's time= rule (docs/server.md): the sun at instant t (parseDateTime's
// fields) over the place, or null when it is below the horizon there.
export function sunLightAt(t, place) {
  const s = sunPosition(t, { lat: place.lat, lon: place.lon });
  if (!(s.elevation > 0)) return null;
  return { ...s, direction: sunDirectionEnu(s.azimuth, s.elevation) };
}

// The UT instant of parseDateTime's fields, as a Date.
export function instantOf(t) {
  return new Date(Date.UTC(t.year, t.month - 1, t.day, t.hour, t.minute, Math.floor(t.second)) - t.timezone * 3600e3);
}

// Light direction of the sun at a place and UT instant (NREL SPA, core/sun.js); the
// sun below the horizon is clamped to 0.5° (a map keeps a light; its shadows get long).
export function sunLight(lon, lat, date, minutesUtc) {
  const [year, month, day] = date.split('-').map(Number);
  const s = sunPosition({ year, month, day, hour: 0, minute: minutesUtc, second: 0, timezone: 0 }, { lat, lon });
  return { ...s, direction: anglesToLight(s.azimuth, Math.max(s.elevation, 0.5)) };
}

export function lightToAngles(dir) {
  const [x, y, z] = dir;
  const len = Math.hypot(x, y, z) || 1;
  let az = Math.atan2(x, y) / DEG;
  if (az < 0) az += 360;
  return { azimuth: az, elevation: Math.asin(z / len) / DEG };
}

// Azimuth (clockwise from north) and elevation, degrees → unit vector towards the light.
export const anglesToLight = sunDirectionEnu;

const toHex = (c) => '#' + c.map((v) => Math.round(Math.min(1, Math.max(0, v)) * 255).toString(16).padStart(2, '0')).join('');
const fromHex = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16) / 255);

// Tone count change: keep the ends, derive the middle tone and thresholds.
export function setToneCount(style, n) {
  const s = structuredClone(style);
  const colors = s.tones.colors;
  const th = s.tones.thresholds;
  if (n === colors.length) return s;
  if (n === 2) {
    s.tones.colors = [colors[0], colors[colors.length - 1]];
    s.tones.thresholds = [th.length ? th.reduce((a, b) => a + b, 0) / th.length : 0.35];
  } else {
    const mid = colors[0].map((v, i) => (v + colors[1][i]) / 2);
    const t = th[0] ?? 0.35;
    s.tones.colors = [colors[0], mid, colors[1]];
    s.tones.thresholds = [Math.max(0, t - 0.2), Math.min(1, t + 0.25)];
  }
  return s;
}

// place: {lon, lat} of the view, for the sun's date/time controls (omitted: none);
// place.utc (a Date, optional) is the instant they start at (default: now).
export function createPanel(container, initialStyle, onChange, place = null) {
  let style = structuredClone(initialStyle);
  const root = document.createElement('form');
  root.className = 'merian-panel';
  root.setAttribute('aria-label', 'Style');
  root.addEventListener('submit', (e) => e.preventDefault());
  container.appendChild(root);

  const row = (label, input) => {
    const l = document.createElement('label');
    l.textContent = label + ' ';
    l.appendChild(input);
    root.appendChild(l);
    return input;
  };
  const input = (type, attrs) => Object.assign(document.createElement('input'), { type, ...attrs });

  const toneCount = document.createElement('select');
  toneCount.name = 'tones';
  for (const n of [2, 3]) toneCount.appendChild(Object.assign(document.createElement('option'), { value: String(n), textContent: `${n} tones` }));
  row('Tones', toneCount);
  const colorBox = document.createElement('span');
  colorBox.className = 'merian-tone-colors';
  root.appendChild(colorBox);
  const edge = row('Edges', input('range', { name: 'edge-strength', min: 0, max: 1, step: 0.05 }));
  const az = row('Light azimuth', input('range', { name: 'light-azimuth', min: 0, max: 360, step: 1 }));
  const el = row('Light elevation', input('range', { name: 'light-elevation', min: 5, max: 90, step: 1 }));
  const strokes = addStrokeControls(row, input, () => style, () => emit());

  let sunDate = null, sunTime = null, sunLabel = null;
  if (place && Number.isFinite(place.lon) && Number.isFinite(place.lat)) {
    const now = place.utc instanceof Date ? place.utc : new Date();
    sunDate = row('Sun date', input('date', { name: 'sun-date', value: now.toISOString().slice(0, 10) }));
    sunTime = row('Time (UTC)', input('range', { name: 'sun-time', min: 0, max: 1439, step: 5,
      value: String(now.getUTCHours() * 60 + now.getUTCMinutes()) }));
    sunLabel = document.createElement('output');
    root.appendChild(sunLabel);
  }

  const emit = () => onChange(structuredClone(style));
  const renderColors = () => {
    colorBox.replaceChildren();
    style.tones.colors.forEach((c, i) => {
      const ci = input('color', { name: `tone-${i}`, value: toHex(c), title: `tone ${i + 1}` });
      ci.addEventListener('input', () => { style.tones.colors[i] = fromHex(ci.value); emit(); });
      colorBox.appendChild(ci);
    });
  };
  const sync = () => {
    toneCount.value = String(style.tones.colors.length);
    edge.value = String(style.edges.strength);
    const a = lightToAngles(style.light.direction);
    az.value = String(Math.round(a.azimuth));
    el.value = String(Math.round(a.elevation));
    renderColors();
    if (style.strokes) strokes.sync();
  };
  toneCount.addEventListener('change', () => { style = setToneCount(style, Number(toneCount.value)); sync(); emit(); });
  edge.addEventListener('input', () => { style.edges.strength = Number(edge.value); emit(); });
  const light = () => { style.light.direction = anglesToLight(Number(az.value), Number(el.value)); emit(); };
  az.addEventListener('input', light);
  el.addEventListener('input', light);
  const sun = () => {
    if (!sunDate.value) return;
    const minutes = Number(sunTime.value);
    const s = sunLight(place.lon, place.lat, sunDate.value, minutes);
    style.light.direction = s.direction;
    const hh = String(Math.floor(minutes / 60)).padStart(2, '0'), mm = String(minutes % 60).padStart(2, '0');
    sunLabel.textContent = `${hh}:${mm} UTC — sun ${s.azimuth.toFixed(1)}° / ${s.elevation.toFixed(1)}°`;
    const a = lightToAngles(style.light.direction);
    az.value = String(Math.round(a.azimuth));
    el.value = String(Math.round(a.elevation));
    emit();
  };
  if (sunDate) {
    sunDate.addEventListener('input', sun);
    sunTime.addEventListener('input', sun);
  }
  sync();
  return {
    element: root,
    get style() { return structuredClone(style); },
    setStyle(s) { style = structuredClone(s); sync(); },
  };
}
