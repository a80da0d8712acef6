// Merges the tiler bench figures into one JSON file, prints a summary and
// draws the quantisation sweep (bytes per building vs max vertex error) as
// an SVG chart. No dependencies beyond node.
//   node scripts/bench/tiler_chart.mjs BENCH.json OUT.json OUT.svg [--rss-kb N] [--dir-bytes N] [--report report.json]
import { readFileSync, writeFileSync } from 'node:fs';

const [benchPath, outJson, outSvg, ...rest] = process.argv.slice(2);
const opt = {};
for (let i = 0; i < rest.length; i += 2) opt[rest[i].replace(/^--/, '')] = rest[i + 1];
const bench = JSON.parse(readFileSync(benchPath, 'utf8'));
const e2e = bench.end_to_end;
const report = opt.report ? JSON.parse(readFileSync(opt.report, 'utf8')) : null;

const result = {
  input: bench.input,
  buildings_out: e2e.buildings_out,
  buildings_in: e2e.buildings_in,
  buildings_per_s: e2e.buildings_per_s_median,
  buildings_per_s_best: e2e.buildings_per_s_best,
  buildings_per_cpu_s: e2e.buildings_per_cpu_s,
  median_total_ms: e2e.median_total_ms,
  median_timings_ms: e2e.median_timings_ms,
  load_average_1min: opt.load ? Number(opt.load) : null,
  cpus: e2e.threads,
  peak_rss_kb: opt['rss-kb'] ? Number(opt['rss-kb']) : null,
  glb_bytes_per_building: e2e.glb_bytes_per_building,
  output_bytes_per_building: opt['dir-bytes'] ? Number(opt['dir-bytes']) / e2e.buildings_out : null,
  cli_report_timings_ms: report ? report.timings_ms : null,
  targets: { buildings_per_s: 10000, bytes_per_building: 1024 },
  bytes_per_building_by_part: bench.bytes_per_building_by_part,
  quantisation_sweep: bench.quantisation_sweep,
  draco_speed_sweep: bench.draco_speed_sweep,
};
writeFileSync(outJson, JSON.stringify(result, null, 2) + '\n');

// ---- SVG: x = max vertex error (mm, log scale), y = bytes per building
const W = 640, H = 400, L = 70, R = 40, T = 40, B = 60;
const pts = bench.quantisation_sweep;
const xs = pts.map((p) => Math.log10(p.max_vertex_error_mm));
const ys = pts.map((p) => p.bytes_per_building);
const x0 = Math.floor(Math.min(...xs)), x1 = Math.ceil(Math.max(...xs));
const y0 = Math.floor(Math.min(...ys) / 50) * 50, y1 = Math.ceil(Math.max(...ys) / 50) * 50;
const sx = (v) => L + ((v - x0) / (x1 - x0 || 1)) * (W - L - R);
const sy = (v) => H - B - ((v - y0) / (y1 - y0 || 1)) * (H - T - B);
const el = [];
el.push(`<rect width="${W}" height="${H}" fill="white"/>`);
el.push(`<text x="${W / 2}" y="22" text-anchor="middle" font-size="15">Draco position bits: bytes per building vs max vertex error</text>`);
for (let d = x0; d <= x1; ++d) {
  el.push(`<line x1="${sx(d)}" y1="${T}" x2="${sx(d)}" y2="${H - B}" stroke="#ddd"/>`);
  el.push(`<text x="${sx(d)}" y="${H - B + 18}" text-anchor="middle" font-size="12">${10 ** d} mm</text>`);
}
for (let v = y0; v <= y1; v += 50) {
  el.push(`<line x1="${L}" y1="${sy(v)}" x2="${W - R}" y2="${sy(v)}" stroke="#ddd"/>`);
  el.push(`<text x="${L - 8}" y="${sy(v) + 4}" text-anchor="end" font-size="12">${v}</text>`);
}
el.push(`<text x="${W / 2}" y="${H - 15}" text-anchor="middle" font-size="13">max vertex error after decoding (mm, log)</text>`);
el.push(`<text x="18" y="${H / 2}" text-anchor="middle" font-size="13" transform="rotate(-90 18 ${H / 2})">bytes per building</text>`);
el.push(`<polyline fill="none" stroke="#245" stroke-width="2" points="${pts.map((p, i) => `${sx(xs[i])},${sy(ys[i])}`).join(' ')}"/>`);
pts.forEach((p, i) => {
  el.push(`<circle cx="${sx(xs[i])}" cy="${sy(ys[i])}" r="4" fill="#245"/>`);
  el.push(`<text x="${sx(xs[i]) + 6}" y="${sy(ys[i]) - 8}" font-size="11">${p.position_bits} bits</text>`);
});
writeFileSync(outSvg, `<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" font-family="sans-serif">\n${el.join('\n')}\n</svg>\n`);

const f = (v, d = 0) => (v == null ? 'n/a' : Number(v).toFixed(d));
console.log(`merian-tiler bench on ${bench.input.join(' ')}`);
console.log(`  buildings out/in        ${result.buildings_out}/${result.buildings_in}`);
console.log(`  buildings/s (wall, med) ${f(result.buildings_per_s)}  best ${f(result.buildings_per_s_best)}  per CPU-s ${f(result.buildings_per_cpu_s)}  (target ≥ 10000)`);
console.log(`  end to end (median)     ${f(result.median_total_ms, 1)} ms  (load average ${result.load_average_1min ?? 'n/a'} on ${result.cpus} CPUs)`);
console.log(`  peak RSS                ${f(result.peak_rss_kb)} kB`);
console.log(`  bytes/building          glb ${f(result.glb_bytes_per_building)}  whole output ${f(result.output_bytes_per_building)}  (target ≤ 1024)`);
console.log(`  bytes/building by part  ${Object.entries(bench.bytes_per_building_by_part).map(([k, v]) => `${k} ${f(v)}`).join(', ')}`);
for (const p of pts) console.log(`  ${p.position_bits} bits: ${f(p.bytes_per_building)} B/building, max error ${f(p.max_vertex_error_mm, 2)} mm`);
console.log(`wrote ${outJson} and ${outSvg}`);
