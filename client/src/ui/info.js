// The picked building's properties, as a definition list; textContent only (OSM
// tag values are untrusted text).
const ORDER = ['name', 'source_id', 'building', 'surface', 'height', 'min_height', 'levels', 'roof_shape', 'roof_colour', 'fallbacks'];

export function createInfoBox(container) {
  const box = document.createElement('aside');
  box.className = 'merian-info';
  box.hidden = true;
  box.setAttribute('aria-live', 'polite');
  container.appendChild(box);
  return {
    element: box,
    show(properties) {
      box.replaceChildren();
      if (!properties) { box.hidden = true; return; }
      const dl = document.createElement('dl');
      const keys = [...ORDER.filter((k) => k in properties), ...Object.keys(properties).filter((k) => !ORDER.includes(k))];
      for (const k of keys) {
        const dt = document.createElement('dt');
        dt.textContent = k;
        const dd = document.createElement('dd');
        const v = properties[k];
        dd.textContent = v === null || v === undefined ? '—' : typeof v === 'number' && !Number.isInteger(v) ? v.toFixed(2) : String(v);
        if (k in properties) dd.dataset.property = k;
        dl.append(dt, dd);
      }
      box.appendChild(dl);
      box.hidden = false;
    },
  };
}
