// Panel rows for the stylized strokes (config/styles/README.md `strokes.*`): weight
// against the image-space edge map (the panel's "Edges" row), width, jitter, stroke
// texture for every edge class, creases or silhouettes only. Edits `get()`'s style
// in place and calls emit().
export const STROKE_TEXTURES = ['pencil', 'ink', 'brush', 'chalk'];

export function addStrokeControls(row, input, get, emit) {
  const weight = row('Strokes', input('range', { name: 'stroke-weight', min: 0, max: 1, step: 0.05 }));
  const width = row('Stroke width', input('range', { name: 'stroke-width', min: 0.5, max: 8, step: 0.25 }));
  const jitter = row('Stroke jitter', input('range', { name: 'stroke-jitter', min: 0, max: 12, step: 0.5 }));
  const texture = document.createElement('select');
  texture.name = 'stroke-texture';
  texture.appendChild(Object.assign(document.createElement('option'), { value: 'style', textContent: 'per class (style)' }));
  STROKE_TEXTURES.forEach((t, i) => texture.appendChild(Object.assign(document.createElement('option'), { value: String(i), textContent: t })));
  row('Stroke texture', texture);
  const creases = row('Creases', input('checkbox', { name: 'stroke-creases' }));
  let perClass = null;
  const sync = () => {
    const s = get().strokes;
    weight.value = String(s.weight);
    width.value = String(s.width);
    jitter.value = String(s.length_jitter);
    creases.checked = s.creases > 0.5;
    const rows = new Set(s.class_texture);
    texture.value = perClass === null && rows.size === 1 ? String(s.class_texture[0]) : 'style';
  };
  weight.addEventListener('input', () => { get().strokes.weight = Number(weight.value); emit(); });
  width.addEventListener('input', () => { get().strokes.width = Number(width.value); emit(); });
  jitter.addEventListener('input', () => {
    // length jitter in px, tilt a quarter of it: strokes start and end near the corners
    get().strokes.length_jitter = Number(jitter.value);
    get().strokes.tilt = Number(jitter.value) / 4;
    emit();
  });
  creases.addEventListener('change', () => { get().strokes.creases = creases.checked ? 1 : 0; emit(); });
  texture.addEventListener('change', () => {
    const s = get().strokes;
    if (texture.value === 'style') {
      if (perClass) s.class_texture = perClass;
      perClass = null;
    } else {
      if (perClass === null) perClass = [...s.class_texture];
      s.class_texture = s.class_texture.map(() => Number(texture.value));
    }
    emit();
  });
  return { sync };
}
