#!/usr/bin/env bash
# Roof methods, speed against accuracy, on the Den Haag LoD2 model: for every
# BuildingPart our roof (skeleton chain, simplified footprints at several
# tolerances, flat, plausible guess) against the model's RoofSurfaces —
# vertical RMSE on a grid, ms per building, buildings/s
# (tiler/src/bench/roof_accuracy.cpp) → $OUT/roofs.json and $OUT/roofs.svg.
#   MERIAN_BUILD_DIR    build directory (default build/); OUT defaults to <build>/bench
#   MERIAN_DENHAAG_ZIP  the model (default /work/shared/data/citymodel/DenHaag_01.city.json.zip;
#                       licensed: unzipped to a temp dir only, never into the repository)
#   GRID, TOLERANCES    sample spacing in m (0.5), simplification tolerances (0.25,0.5,1,2)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
BUILD_DIR=${MERIAN_BUILD_DIR:-$PWD/build}
OUT=${OUT:-$BUILD_DIR/bench}
ZIP=${MERIAN_DENHAAG_ZIP:-/work/shared/data/citymodel/DenHaag_01.city.json.zip}
BIN=$BUILD_DIR/tiler/merian-roof-bench
[ -x "$BIN" ] || { echo "bench/roofs: $BIN is not built (target merian-roof-bench)" >&2; exit 1; }
if [ ! -f "$ZIP" ]; then
  echo "bench/roofs: skipped — the Den Haag model $ZIP is absent (set MERIAN_DENHAAG_ZIP)" >&2
  exit 0
fi
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
unzip -q "$ZIP" -d "$TMP"
CITY=$(find "$TMP" -name '*.city.json' | head -n 1)
mkdir -p "$OUT"
"$BIN" "$CITY" --grid "${GRID:-0.5}" --tolerances "${TOLERANCES:-0.25,0.5,1,2}" -o "$OUT/roofs.json"
node scripts/bench/roofs_chart.mjs "$OUT/roofs.json" "$OUT/roofs.svg"
echo "bench/roofs: $OUT/roofs.json $OUT/roofs.svg"
