// Entry point of the browser viewer (client/index.html). Reads the URL parameters,
// checks WebGL2, loads style, Draco decoder and tileset, and exposes
// window.merianViewer = {whenIdle(), pick(x, y), camera, setCamera(c), style,
// setStyle(s), status(), loadTimings(), measureFrames(n), measurePasses(n), facadeLevelCounts(),
// facadeLevelsByTile(), ready} for tests and embedding.
import { parseViewerParams } from './core/params.js';
import { Viewer } from './ui/viewer.js';
import { createPanel, instantOf, sunLightAt } from './ui/panel.js';
import { createInfoBox } from './ui/info.js';
import { loadDracoDecoder } from './ui/draco.js';
import { createTileParser } from './ui/tile_parser.js';

const canvas = document.getElementById('merian-canvas');
const messageBox = document.getElementById('merian-message');
const statusLine = document.getElementById('merian-status');
const container = document.getElementById('merian-viewer');

function showMessage(text) {
  messageBox.textContent = text;
  messageBox.hidden = false;
}

let viewer = null;
let fatal = null;
let resolveReady;
let rejectReady;
const ready = new Promise((res, rej) => { resolveReady = res; rejectReady = rej; });
ready.catch(() => {}); // reported through the page message and whenIdle()

const info = createInfoBox(container);

function pickAt(x, y) {
  if (!viewer) return null;
  const hit = viewer.pick(x, y);
  info.show(hit ? hit.properties : null);
  return hit;
}

window.merianViewer = {
  ready,
  whenIdle: () => ready.then((v) => v.whenIdle()),
  pick: (x, y) => pickAt(x, y),
  get camera() { return viewer ? viewer.camera : null; },
  set camera(c) { if (viewer) viewer.setGeodeticCamera(c); },
  setCamera: (c) => viewer && viewer.setGeodeticCamera(c),
  get style() { return viewer ? structuredClone(viewer.style) : null; },
  setStyle: (s) => {
    if (!viewer) return { ok: false, error: fatal || 'viewer not ready' };
    const r = viewer.setStyle(s);
    if (r.ok && panel) panel.setStyle(s);
    return r;
  },
  roofPoints: (n) => (viewer ? viewer.roofPoints(n) : []),
  project: (p) => (viewer ? viewer.projectToScreen(p) : null),
  measureFrames: (n) => (viewer ? viewer.measureFrames(n) : NaN),
  facadeLevelCounts: () => (viewer ? viewer.facadeLevelCounts() : [0, 0, 0]),
  facadeLevelsByTile: () => (viewer ? viewer.facadeLevelsByTile() : {}),
  measurePasses: (n) => (viewer ? viewer.measurePasses(n) : []),
  tileStats: () => (viewer ? { ...viewer.tileset.stats, cacheBytes: viewer.tileset.cacheBytes } : null),
  loadTimings: () => (viewer ? viewer.loadTimings.map((t) => ({ ...t })) : []),
  get frames() { return viewer ? viewer.frames : 0; },
  status: () => (viewer ? viewer.summary() : { error: fatal }),
  get error() { return fatal; },
};
let panel = null;

function die(message) {
  fatal = message;
  showMessage(message);
  console.error(`merian: ${message}`);
  rejectReady(new Error(message));
}

async function onlyTileset() {
  const names = (await fetchJson('/tilesets/', 'tileset list')).tilesets ?? [];
  if (names.length === 1) return names[0];
  throw new Error(names.length === 0 ? 'this server serves no tileset'
    : `give tileset= in the URL: this server serves ${names.join(', ')}`);
}

async function fetchJson(url, what) {
  let res;
  try {
    res = await fetch(url);
  } catch (err) {
    throw new Error(`${what} ${url}: request failed: ${err.message}`);
  }
  if (!res.ok) throw new Error(`${what} ${url}: HTTP ${res.status}`);
  try {
    return await res.json();
  } catch (err) {
    throw new Error(`${what} ${url}: not JSON: ${err.message}`);
  }
}

// The address bar follows the camera (debounced), so a view can be shared or reloaded.
let urlTimer = null;
function scheduleUrlUpdate() {
  clearTimeout(urlTimer);
  urlTimer = setTimeout(() => {
    const c = viewer && viewer.camera;
    if (!c) return;
    const q = new URLSearchParams(location.search);
    const put = (k, v, digits) => q.set(k, String(Number(v.toFixed(digits))));
    put('lon', c.lon, 7); put('lat', c.lat, 7); put('height', c.height, 2);
    put('heading', c.heading, 2); put('pitch', c.pitch, 2); put('fov', c.fov, 2);
    history.replaceState(null, '', `${location.pathname}?${q}`);
  }, 300);
}

async function main() {
  const p = parseViewerParams(location.search);
  if (!p.ok) return die(p.error);
  const params = p.value;
  // Without tileset= / style= the server's choice: its only tileset, its default style.
  try {
    if (!params.tileset) params.tileset = await onlyTileset();
    if (!params.style) params.style = (await fetchJson('/styles/', 'style list')).default;
  } catch (err) {
    return die(err.message);
  }

  // Canvas size: exactly w × h with both given (tests), else the window at the device pixel ratio.
  if (params.width) {
    container.classList.add('fixed-size');
    canvas.width = params.width;
    canvas.height = params.height;
    canvas.style.width = `${params.width}px`;
    canvas.style.height = `${params.height}px`;
  } else {
    const fit = () => {
      const dpr = window.devicePixelRatio || 1;
      canvas.width = Math.max(1, Math.round(canvas.clientWidth * dpr));
      canvas.height = Math.max(1, Math.round(canvas.clientHeight * dpr));
      if (viewer) viewer.requestRender();
    };
    fit();
    new ResizeObserver(fit).observe(canvas);
  }

  const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true, premultipliedAlpha: false });
  if (!gl) return die('This viewer needs WebGL2, which this browser does not provide.');
  if (!gl.getExtension('EXT_color_buffer_float')) return die('This viewer needs the WebGL2 extension EXT_color_buffer_float (float render targets), which this browser does not provide.');

  let style, draco, renderer;
  try {
    const gpu = import('./gl/index.js');
    [style, draco] = await Promise.all([
      fetchJson(`/styles/${params.style}.json`, 'style'),
      loadDracoDecoder('/vendor/draco3d/'),
    ]);
    // time=: the sun over the camera's place lights the view, as on /thumbnail.png
    if (params.time && params.camera) {
      const sun = sunLightAt(params.time, params.camera);
      if (sun) style = { ...style, light: { ...style.light, direction: sun.direction } };
      else console.warn('merian: the sun is below the horizon at time= over this view; keeping the style light');
    }
    const { createNprRenderer } = await gpu;
    renderer = await createNprRenderer(gl, { style, shaderBase: '/shaders/' });
  } catch (err) {
    return die(err.message);
  }

  // Tiles are parsed in a worker pool (ui/tile_parser.js); a page may set
  // globalThis.merianParseWorkers before this script runs: 0 parses on this thread
  // (for comparisons), N > 0 uses N workers.
  const workers = globalThis.merianParseWorkers;
  const parser = workers === 0 ? null : createTileParser(Number.isInteger(workers) ? { size: workers } : {});
  viewer = new Viewer({
    canvas, gl, renderer, draco, parser, style, params,
    onStatus: (s) => {
      statusLine.textContent = `${s.drawn}/${s.selected} tiles${s.pending ? `, loading ${s.pending}` : ''}${s.failed ? `, ${s.failed} failed` : ''}`;
    },
    onPick: (hit) => info.show(hit ? hit.properties : null),
    onCameraChange: () => scheduleUrlUpdate(),
  });
  const opened = await viewer.open(`/tilesets/${params.tileset}/tileset.json`);
  if (!opened.ok) return die(opened.error);
  panel = createPanel(container, style, (s) => {
    const r = viewer.setStyle(s);
    if (!r.ok) console.warn(`merian: style rejected: ${r.error}`);
  }, { ...viewer.camera, utc: params.time ? instantOf(params.time) : undefined });
  if (params.time && !params.camera) {
    // no camera in the URL: the place is the framed view's
    const sun = sunLightAt(params.time, viewer.camera);
    if (sun) {
      const lit = { ...style, light: { ...style.light, direction: sun.direction } };
      if (viewer.setStyle(lit).ok) panel.setStyle(lit);
    }
  }
  resolveReady(viewer);
}

main().catch((err) => die(`unexpected error: ${err && err.message ? err.message : err}`));
