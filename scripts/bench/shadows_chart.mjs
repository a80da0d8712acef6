// shadows.json (scripts/bench/shadows.sh) → SVG: ms per frame (x) against IoU (y),
// one colour per method, one point per sun elevation, labelled.
import { readFileSync, writeFileSync } from 'node:fs';

const [input, output] = process.argv.slice(2);
if (!input || !output) {
  console.error('usage: node scripts/bench/shadows_chart.mjs shadows.json shadows.svg');
  process.exit(2);
}
const { rows, scene } = JSON.parse(readFileSync(input, 'utf8'));
const W = 640, H = 420, L = 60, R = 20, T = 40, B = 50;
const xmax = Math.max(...rows.map((r) => r.ms_per_frame)) * 1.1;
const x = (v) => L + (v / xmax) * (W - L - R);
const y = (v) => H - B - v * (H - T - B);
const colors = { none: '#999', ground: '#c80', volumes: '#06c', both: '#080' };
const parts = [
  `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" font-family="sans-serif" font-size="11">`,
  `<text x="${L}" y="20" font-size="13">Shadows: ms per frame vs IoU (${scene})</text>`,
  `<line x1="${L}" y1="${H - B}" x2="${W - R}" y2="${H - B}" stroke="#000"/>`,
  `<line x1="${L}" y1="${T}" x2="${L}" y2="${H - B}" stroke="#000"/>`,
  `<text x="${(W + L) / 2}" y="${H - 12}" text-anchor="middle">ms per frame (OSMesa)</text>`,
  `<text x="14" y="${(H - B + T) / 2}" transform="rotate(-90 14 ${(H - B + T) / 2})" text-anchor="middle">IoU vs ray-cast truth</text>`,
];
for (let i = 0; i <= 4; i++) {
  const v = i / 4;
  parts.push(`<text x="${L - 6}" y="${y(v) + 4}" text-anchor="end">${v.toFixed(2)}</text>`);
  const ms = (xmax * i) / 4;
  parts.push(`<text x="${x(ms)}" y="${H - B + 16}" text-anchor="middle">${ms.toFixed(0)}</text>`);
}
for (const r of rows) {
  parts.push(`<circle cx="${x(r.ms_per_frame).toFixed(1)}" cy="${y(r.iou).toFixed(1)}" r="4" fill="${colors[r.method] ?? '#000'}"/>`);
  parts.push(`<text x="${(x(r.ms_per_frame) + 6).toFixed(1)}" y="${(y(r.iou) - 4).toFixed(1)}" fill="${colors[r.method] ?? '#000'}">${r.elevation}°</text>`);
}
Object.entries(colors).forEach(([m, c], i) => {
  parts.push(`<rect x="${W - R - 90}" y="${T + 14 * i}" width="10" height="10" fill="${c}"/><text x="${W - R - 76}" y="${T + 9 + 14 * i}">${m}</text>`);
});
parts.push('</svg>');
writeFileSync(output, parts.join('\n') + '\n');
