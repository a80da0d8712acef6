#!/usr/bin/env bash
# A city for scale tests and benchmarks: data/osm/Helsinki.osm.pbf replicated N × N
# (merian-tiler replicate: new ids, offsets) and tiled (generalized levels by default,
# docs/tile-format.md "Levels") into OUTDIR with the built merian-tiler,
# unless OUTDIR/tileset.json is already newer than the input and the tiler.
#   usage: scripts/tile-city.sh N OUTDIR
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
N=${1:?usage: scripts/tile-city.sh N OUTDIR}
OUT=${2:?usage: scripts/tile-city.sh N OUTDIR}
INPUT=data/osm/Helsinki.osm.pbf
. scripts/lib/tiler_run.sh
require_tiler tile-city
if up_to_date "$OUT" "$INPUT"; then
  echo "tile-city: $OUT is up to date"
  exit 0
fi
mkdir -p "$(dirname "$OUT")"
city=$(dirname "$OUT")/helsinki-${N}x${N}.osm.pbf
start=$(date +%s)
run_logged tile-city "$INPUT replicated ${N}x${N}" "$TILER" replicate "$N" "$INPUT" "$city"
run_logged tile-city "$INPUT replicated ${N}x${N}" "$TILER" "$city" -o "$OUT"
echo "tile-city: $INPUT ${N}x${N} -> $OUT in $(( $(date +%s) - start )) s"
