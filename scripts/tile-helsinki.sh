#!/usr/bin/env bash
# Tiles data/osm/Helsinki.osm.pbf into OUTDIR with the built merian-tiler, unless
# OUTDIR/tileset.json is already newer than both the input and the tiler.
#   usage: scripts/tile-helsinki.sh OUTDIR
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
OUT=${1:?usage: scripts/tile-helsinki.sh OUTDIR}
INPUT=data/osm/Helsinki.osm.pbf
. scripts/lib/tiler_run.sh
require_tiler tile-helsinki
if up_to_date "$OUT" "$INPUT"; then
  echo "tile-helsinki: $OUT is up to date"
  exit 0
fi
mkdir -p "$(dirname "$OUT")"
start=$(date +%s)
run_logged tile-helsinki "$INPUT" "$TILER" "$INPUT" -o "$OUT"
echo "tile-helsinki: $INPUT -> $OUT in $(( $(date +%s) - start )) s"
