#!/usr/bin/env bash
# Tiler benchmark on the Helsinki extract: buildings/s end to end (timed
# inside the process, so process start is excluded), peak RSS, bytes per
# building, and the Draco position-quantisation sweep (bytes per building vs
# max vertex error), written to $BUILD/bench/tiler.json and drawn as
# $BUILD/bench/tiler-quantisation.svg.
#   MERIAN_BUILD_DIR (default: build)   where merian-tiler{,-bench} were built
#   RUNS (default: 5)                   in-process end-to-end runs (median reported)
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${MERIAN_BUILD_DIR:-build}
INPUT=${1:-data/osm/Helsinki.osm.pbf}
TILER=$BUILD/tiler/merian-tiler
BENCH=$BUILD/tiler/merian-tiler-bench
for b in "$TILER" "$BENCH"; do
  [[ -x $b ]] || { echo "missing $b: cmake --build $BUILD --target merian-tiler merian-tiler-bench" >&2; exit 1; }
done
OUT=$BUILD/bench
mkdir -p "$OUT"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

# peak RSS of one ordinary CLI run
/usr/bin/time -v "$TILER" "$INPUT" -o "$TMP/tileset" -q 2> "$TMP/time.txt"
RSS_KB=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$TMP/time.txt")
DIR_BYTES=$(du -sb "$TMP/tileset" | cut -f1)

# the machine may be shared: record its load next to the figures
LOAD=$(cut -d' ' -f1 /proc/loadavg)
"$BENCH" --runs "${RUNS:-5}" "$INPUT" > "$TMP/bench.json"
node scripts/bench/tiler_chart.mjs "$TMP/bench.json" "$OUT/tiler.json" "$OUT/tiler-quantisation.svg" \
  --rss-kb "$RSS_KB" --load "$LOAD" --dir-bytes "$DIR_BYTES" --report "$TMP/tileset/report.json"
