// roofs.json (merian-roof-bench, scripts/bench/roofs.sh) → SVG: median ms per
// non-flat building (x) against median roof RMSE over non-flat roofs (y), one
// point per method and per simplification tolerance; prints a summary.
//   node scripts/bench/roofs_chart.mjs roofs.json roofs.svg
import { readFileSync, writeFileSync } from 'node:fs';
import { scatter } from './svg_chart.mjs';

const [input, output] = process.argv.slice(2);
if (!input || !output) {
  console.error('usage: node scripts/bench/roofs_chart.mjs roofs.json roofs.svg');
  process.exit(2);
}
const bench = JSON.parse(readFileSync(input, 'utf8'));
const colors = { skeleton: '#06c', skeleton_simplified: '#6ad', flat: '#c80', plausible: '#080', skeleton_across: '#a3a' };
const points = bench.methods.map((m) => ({
  x: m.ms.non_flat_median,
  y: m.rmse_m.non_flat.median,
  series: m.method,
  label: m.method === 'skeleton_simplified' ? `${m.tolerance} m` : m.method,
}));
const nonFlat = bench.methods[0].rmse_m.non_flat.n;
writeFileSync(output, scatter({
  title: `LoD2 roofs vs Den Haag: ${nonFlat} non-flat parts, ${bench.grid_m} m grid`,
  xLabel: 'ms per building (median, non-flat)',
  yLabel: 'median roof RMSE (m, non-flat)',
  points,
  colors,
}));
const f = (v, d = 3) => (v == null ? 'n/a' : Number(v).toFixed(d));
console.log(`roof bench on ${bench.input}: ${bench.parts} parts (left out: ${JSON.stringify(bench.left_out)})`);
console.log('method                      RMSE median/p90 all    non-flat          ms med (non-flat)  buildings/s  failures');
for (const m of bench.methods) {
  const a = m.rmse_m.all, n = m.rmse_m.non_flat;
  console.log(`${m.label.padEnd(27)} ${f(a.median)} / ${f(a.p90)}   ${f(n.median)} / ${f(n.p90)}   ${f(m.ms.median)} (${f(m.ms.non_flat_median)})     ${f(m.buildings_per_s, 0).padStart(7)}  ${m.failures}`);
}
console.log(`wrote ${output}`);
