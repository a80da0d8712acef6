#!/usr/bin/env bash
# Tiles data/osm/Helsinki.osm.pbf into OUTDIR with the built merian-tiler, unless
# OUTDIR/tileset.json is already newer than both the input and the tiler.
#   usage: scripts/tile-helsinki.sh OUTDIR
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
OUT=${1:?usage: scripts/tile-helsinki.sh OUTDIR}
BUILD_DIR=${MERIAN_BUILD_DIR:-$PWD/build}
TILER=$BUILD_DIR/tiler/merian-tiler
INPUT=data/osm/Helsinki.osm.pbf
if [ ! -x "$TILER" ]; then
  echo "tile-helsinki: $TILER is not built" >&2
  exit 1
fi
if [ -f "$OUT/tileset.json" ] && [ "$OUT/tileset.json" -nt "$INPUT" ] && [ "$OUT/tileset.json" -nt "$TILER" ]; then
  echo "tile-helsinki: $OUT is up to date"
  exit 0
fi
mkdir -p "$(dirname "$OUT")"
log=$(mktemp)
start=$(date +%s)
if ! "$TILER" "$INPUT" -o "$OUT" >"$log" 2>&1; then
  cat "$log" >&2
  rm -f "$log"
  echo "tile-helsinki: merian-tiler failed on $INPUT" >&2
  exit 1
fi
rm -f "$log"
echo "tile-helsinki: $INPUT -> $OUT in $(( $(date +%s) - start )) s"
