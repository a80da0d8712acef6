#!/usr/bin/env bash
# Shadow methods, speed against accuracy: ms per frame and shadow IoU against CPU
# ray-cast ground truth for none / ground only / volumes / both at sun elevations
# 60°, 30°, 10°, 3° — OSMesa on the box scene (512²) and on the Helsinki tiles
# (640×480), the browser on the same Helsinki view — plus shadow-volume bytes per
# building → $OUT/shadows.json and $OUT/shadows.svg (scripts/bench/shadows.mjs).
#   MERIAN_BUILD_DIR         build directory (default build/); OUT defaults to <build>/bench
#   MERIAN_HELSINKI_TILESET  the tiled extract (default <build>/test-data/helsinki)
#   extra arguments go to shadows.mjs (--frames N, --no-browser)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
export MERIAN_BUILD_DIR=${MERIAN_BUILD_DIR:-$PWD/build}
export MERIAN_HELSINKI_TILESET=${MERIAN_HELSINKI_TILESET:-$MERIAN_BUILD_DIR/test-data/helsinki}
OUT=${OUT:-$MERIAN_BUILD_DIR/bench}
BIN=$MERIAN_BUILD_DIR/tests/server/render_shadow_tests
[ -x "$BIN" ] || { echo "bench/shadows: $BIN is not built (target render_shadow_tests)" >&2; exit 1; }
./scripts/tile-helsinki.sh "$MERIAN_HELSINKI_TILESET" >/dev/null
mkdir -p "$OUT"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
MERIAN_SHADOW_BENCH="$TMP/boxes.json" MERIAN_SHADOW_BENCH_HELSINKI="$TMP/helsinki.json" \
  "$BIN" --gtest_filter='*.Benchmark'
node scripts/bench/shadows.mjs "$TMP/boxes.json" "$TMP/helsinki.json" "$OUT" "$@"
