// Summarises scripts/bench/tiler_scale.sh's runs (one per input size and option set) into
// JSON, prints a table and draws throughput and peak RSS against input size, side by side.
//   node scripts/bench/tiler_scale_chart.mjs RUNS.json OUT.json OUT.svg
import { readFileSync, writeFileSync } from 'node:fs';
import { scatter } from './svg_chart.mjs';

const [runsPath, outJson, outSvg] = process.argv.slice(2);
const runs = JSON.parse(readFileSync(runsPath, 'utf8'));

const rows = runs.map((r) => {
  const c = r.report.counts;
  const totalS = r.report.timings_ms.total / 1000;
  return {
    copies: `${r.n}x${r.n}`,
    flags: r.flags,
    buildings_in: c.buildings_in,
    buildings_out: c.buildings_out,
    tiles: c.tiles,
    total_s: +totalS.toFixed(2),
    cpu_s: r.cpu_s,
    buildings_per_s: Math.round(c.buildings_in / totalS),
    buildings_per_cpu_s: Math.round(c.buildings_in / r.cpu_s),
    peak_rss_mb: +(r.peak_rss_kb / 1024).toFixed(1),
    rss_bytes_per_building: Math.round((r.peak_rss_kb * 1024) / Math.max(1, c.buildings_in)),
    load_average_1min: r.load,
    timings_ms: r.report.timings_ms,
  };
});
const goals = { buildings_per_s: { default: 10000, '--lod1': 20000 }, peak_rss_mb_at_1m: 300, rss_flat_within: 1.5 };
writeFileSync(outJson, JSON.stringify({ goals, runs: rows }, null, 2) + '\n');
for (const r of rows)
  console.log(`${r.copies.padStart(6)} ${r.flags.padEnd(8)} ${String(r.buildings_in).padStart(8)} buildings  ` +
    `${String(r.buildings_per_s).padStart(6)} /s  ${String(r.buildings_per_cpu_s).padStart(6)} /cpu-s  ` +
    `${String(r.peak_rss_mb).padStart(7)} MB peak (${r.rss_bytes_per_building} B/building)  load ${r.load_average_1min}`);

const colors = { default: '#1f77b4', '--lod1': '#d62728' };
const series = (y) => rows.map((r) => ({ x: r.buildings_in / 1000, y: y(r), series: r.flags, label: r.copies }));
const left = scatter({ title: 'Tiler throughput vs input size (Helsinki replicated)', xLabel: 'buildings (thousands)',
  yLabel: 'buildings / s', points: series((r) => r.buildings_per_s), colors });
const right = scatter({ title: 'Tiler peak RSS vs input size', xLabel: 'buildings (thousands)',
  yLabel: 'peak RSS (MB)', points: series((r) => r.peak_rss_mb), colors });
// two charts side by side in one SVG: each is a complete <svg>, nested at its offset
const inner = (svg, x) => svg.replace('<svg ', `<svg x="${x}" `);
writeFileSync(outSvg, `<svg xmlns="http://www.w3.org/2000/svg" width="1280" height="420">\n${inner(left, 0)}${inner(right, 640)}</svg>\n`);
console.log(`wrote ${outJson} and ${outSvg}`);
