// A small scatter chart as SVG text, in the style of the other bench charts
// (white, thin axes, sans-serif 11 px, labelled points, legend top right).
// No dependencies. Used by roofs_chart.mjs; other charts may move onto it.
//   scatter({title, xLabel, yLabel, points: [{x, y, label, series}], colors: {series: colour}})

const nice = (v) => {
  const e = 10 ** Math.floor(Math.log10(v || 1));
  return [1, 2, 2.5, 5, 10].map((m) => m * e).find((s) => s >= v) ?? v;
};

export function scatter({ title, xLabel, yLabel, points, colors = {}, W = 640, H = 420 }) {
  const L = 60, R = 150, T = 40, B = 50;
  const xmax = nice(Math.max(...points.map((p) => p.x)) * 1.1);
  const ymax = nice(Math.max(...points.map((p) => p.y)) * 1.1);
  const x = (v) => L + (v / xmax) * (W - L - R);
  const y = (v) => H - B - (v / ymax) * (H - T - B);
  const el = [
    `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" font-family="sans-serif" font-size="11">`,
    `<rect width="${W}" height="${H}" fill="white"/>`,
    `<text x="${L}" y="20" font-size="13">${title}</text>`,
    `<line x1="${L}" y1="${H - B}" x2="${W - R}" y2="${H - B}" stroke="#000"/>`,
    `<line x1="${L}" y1="${T}" x2="${L}" y2="${H - B}" stroke="#000"/>`,
    `<text x="${(W - R + L) / 2}" y="${H - 12}" text-anchor="middle">${xLabel}</text>`,
    `<text x="14" y="${(H - B + T) / 2}" transform="rotate(-90 14 ${(H - B + T) / 2})" text-anchor="middle">${yLabel}</text>`,
  ];
  for (let i = 0; i <= 4; i++) {
    el.push(`<line x1="${L}" y1="${y((ymax * i) / 4)}" x2="${W - R}" y2="${y((ymax * i) / 4)}" stroke="#eee"/>`);
    el.push(`<text x="${L - 6}" y="${y((ymax * i) / 4) + 4}" text-anchor="end">${+((ymax * i) / 4).toPrecision(3)}</text>`);
    el.push(`<text x="${x((xmax * i) / 4)}" y="${H - B + 16}" text-anchor="middle">${+((xmax * i) / 4).toPrecision(3)}</text>`);
  }
  for (const p of points) {
    const c = colors[p.series] ?? '#000';
    el.push(`<circle cx="${x(p.x).toFixed(1)}" cy="${y(p.y).toFixed(1)}" r="4" fill="${c}"/>`);
    if (p.label) el.push(`<text x="${(x(p.x) + 6).toFixed(1)}" y="${(y(p.y) - 4).toFixed(1)}" fill="${c}">${p.label}</text>`);
  }
  Object.entries(colors).forEach(([s, c], i) => {
    el.push(`<rect x="${W - R + 12}" y="${T + 14 * i}" width="10" height="10" fill="${c}"/><text x="${W - R + 26}" y="${T + 9 + 14 * i}">${s}</text>`);
  });
  el.push('</svg>');
  return el.join('\n') + '\n';
}
