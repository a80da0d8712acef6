#!/usr/bin/env bash
# Level-of-abstraction benchmark on Helsinki replicated N × N (default 10): tiles the
# city once (scripts/tile-city.sh, into build/bench/city-N), then runs
# scripts/bench/lod.mjs on it, which writes build/bench/lod.json and lod.svg.
#   usage: scripts/bench/lod.sh [N] [lod.mjs options...]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
BUILD_DIR=${MERIAN_BUILD_DIR:-$PWD/build}
N=${1:-10}
shift || true
./scripts/tile-city.sh "$N" "$BUILD_DIR/bench/city-$N"
node scripts/bench/lod.mjs --tileset "$BUILD_DIR/bench/city-$N" --out "$BUILD_DIR/bench/lod.json" "$@"
