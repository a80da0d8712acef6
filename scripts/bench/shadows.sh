#!/usr/bin/env bash
# Shadow methods, speed against accuracy: ms per frame (OSMesa, 512²) and shadow-mask IoU
# against CPU ray-cast ground truth for none / ground only / volumes / both at sun
# elevations 60°, 30°, 10°, 3° → $OUT/shadows.json and $OUT/shadows.svg.
#   MERIAN_BUILD_DIR  build directory (default build/); OUT defaults to <build>/bench
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
BUILD_DIR=${MERIAN_BUILD_DIR:-$PWD/build}
OUT=${OUT:-$BUILD_DIR/bench}
BIN=$BUILD_DIR/tests/server/render_shadow_tests
[ -x "$BIN" ] || { echo "bench/shadows: $BIN is not built (target render_shadow_tests)" >&2; exit 1; }
mkdir -p "$OUT"
MERIAN_SHADOW_BENCH="$OUT/shadows.json" "$BIN" --gtest_filter='ShadowScene.Benchmark'
node scripts/bench/shadows_chart.mjs "$OUT/shadows.json" "$OUT/shadows.svg"
echo "bench/shadows: $OUT/shadows.json $OUT/shadows.svg"
