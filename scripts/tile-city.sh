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
BUILD_DIR=${MERIAN_BUILD_DIR:-$PWD/build}
TILER=${MERIAN_TILER_BIN:-$BUILD_DIR/tiler/merian-tiler}
INPUT=data/osm/Helsinki.osm.pbf
if [ ! -x "$TILER" ]; then
  echo "tile-city: $TILER is not built" >&2
  exit 1
fi
if [ -f "$OUT/tileset.json" ] && [ "$OUT/tileset.json" -nt "$INPUT" ] && [ "$OUT/tileset.json" -nt "$TILER" ]; then
  echo "tile-city: $OUT is up to date"
  exit 0
fi
mkdir -p "$(dirname "$OUT")"
city=$(dirname "$OUT")/helsinki-${N}x${N}.osm.pbf
log=$(mktemp)
start=$(date +%s)
if ! "$TILER" replicate "$N" "$INPUT" "$city" >"$log" 2>&1 || ! "$TILER" "$city" -o "$OUT" >>"$log" 2>&1; then
  cat "$log" >&2
  rm -f "$log"
  echo "tile-city: merian-tiler failed on $INPUT replicated ${N}x${N}" >&2
  exit 1
fi
rm -f "$log"
echo "tile-city: $INPUT ${N}x${N} -> $OUT in $(( $(date +%s) - start )) s"
