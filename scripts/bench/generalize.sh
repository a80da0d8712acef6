#!/usr/bin/env bash
# Generalization benchmark (docs/tile-format.md "Levels"): the Helsinki
# extract replicated N × N (default 10: 62,700 buildings), tiled once with
# generalized levels (the default) and once with --no-generalize. Prints and writes to
# $BUILD/bench/generalize.json: buildings/s of the generalization stage
# (buildings below each inner tile, summed over levels, per second of
# timings_ms.generalize), its share of the tiler's summed stage time and of the
# wall time, bytes of the levels against the leaves, solids per level, and the
# root tile's bytes (what an overview of the whole city loads first).
#   MERIAN_BUILD_DIR (default: build)   where merian-tiler was built
#   N (default 10)                      copies per side
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${MERIAN_BUILD_DIR:-build}
N=${N:-10}
TILER=$BUILD/tiler/merian-tiler
[[ -x $TILER ]] || { echo "missing $TILER: cmake --build $BUILD --target merian-tiler" >&2; exit 1; }
OUT=$BUILD/bench
mkdir -p "$OUT"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
"$TILER" replicate "$N" data/osm/Helsinki.osm.pbf "$TMP/city.osm.pbf"
LOAD=$(cut -d' ' -f1 /proc/loadavg)
"$TILER" "$TMP/city.osm.pbf" -o "$TMP/levels" -q
"$TILER" "$TMP/city.osm.pbf" -o "$TMP/flat" -q --no-generalize
node - "$TMP/levels" "$TMP/flat" "$OUT/generalize.json" "$N" "$LOAD" <<'JS'
const fs = require('fs');
const [levels, flat, out, n, load] = process.argv.slice(2);
const report = JSON.parse(fs.readFileSync(`${levels}/report.json`, 'utf8'));
const flatReport = JSON.parse(fs.readFileSync(`${flat}/report.json`, 'utf8'));
const tileset = JSON.parse(fs.readFileSync(`${levels}/tileset.json`, 'utf8'));
const t = report.timings_ms, g = report.generalization;
// bytes and largest error per level (depth of the inner tiles)
const perLevel = [];
const walk = (tile, depth) => {
  if (!tile.children) return;
  const size = fs.statSync(`${levels}/${tile.content.uri}`).size;
  perLevel[depth] = perLevel[depth] || { level: depth, tiles: 0, bytes: 0, geometric_error_max: 0 };
  perLevel[depth].tiles += 1;
  perLevel[depth].bytes += size;
  perLevel[depth].geometric_error_max = Math.max(perLevel[depth].geometric_error_max, tile.geometricError);
  tile.children.forEach((k) => walk(k, depth + 1));
};
walk(tileset.root, 0);
// buildings handled by the stage: each is generalized once in every inner tile above its leaf
const leafDepths = [];
const leafWalk = (tile, d) => (tile.children ? tile.children.forEach((k) => leafWalk(k, d + 1)) : leafDepths.push(d));
leafWalk(tileset.root, 0);
const buildings = report.counts.buildings_out;
const handled = buildings * (leafDepths.reduce((a, b) => a + b, 0) / leafDepths.length);
const stageSum = t.read + t.repair + t.model + t.derive + t.encode + t.tile + t.generalize;
const result = {
  city: `Helsinki ${n} x ${n}`,
  load_average: Number(load),
  buildings,
  inner_tiles: g.tiles,
  leaf_tiles: report.counts.tiles,
  solids: g.solids,
  merged: g.merged,
  outliers: g.outliers,
  below_pixel: g.below_pixel,
  landmark_tier: g.landmark_tier,
  cells: g.cells,
  cell_fallback: g.cell_fallback,
  generalize_ms: t.generalize,
  generalize_buildings_per_s: handled / (t.generalize / 1000),
  generalize_share_of_stage_time: t.generalize / stageSum,
  levels_wall_ms: t.levels_wall,
  total_ms: t.total,
  total_ms_no_generalize: flatReport.timings_ms.total,
  levels_wall_share: t.levels_wall / t.total,
  leaf_glb_bytes: report.counts.glb_bytes,
  level_glb_bytes: g.glb_bytes,
  root_tile_bytes: fs.statSync(`${levels}/${tileset.root.content.uri}`).size,
  root_bytes_share_of_leaves: fs.statSync(`${levels}/${tileset.root.content.uri}`).size / report.counts.glb_bytes,
  root_geometric_error: tileset.root.geometricError,
  levels: perLevel.filter(Boolean),
};
fs.writeFileSync(out, JSON.stringify(result, null, 2) + '\n');
console.log(JSON.stringify(result, null, 2));
JS
