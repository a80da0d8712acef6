#!/usr/bin/env bash
# Builds everything (scripts/setup.sh), tiles Helsinki and a 3 × 3 Helsinki for the tests, runs the C++
# tests (ctest) and the JS tests (node --test over tests/**/*.test.mjs), and ends
# with one line: "N passed, N failed" (ctest and node summed). Exit status 0 only
# when nothing failed.
#   MERIAN_BUILD_DIR  build directory (default build/)
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD
export MERIAN_BUILD_DIR=${MERIAN_BUILD_DIR:-$ROOT/build}
export MERIAN_HELSINKI_TILESET=${MERIAN_HELSINKI_TILESET:-$MERIAN_BUILD_DIR/test-data/helsinki}
export MERIAN_CITY_TILESET=${MERIAN_CITY_TILESET:-$MERIAN_BUILD_DIR/test-data/city3}
t0=$(date +%s)
passed=0
failed=0

if ! ./scripts/setup.sh; then
  echo "test: setup failed" >&2
  echo "0 passed, 1 failed"
  exit 1
fi
t_build=$(date +%s)

# Tiling Helsinki is itself a check: a failure counts, and the tests that need the
# tileset fail too (they are told to expect it through MERIAN_HELSINKI_TILESET).
if ./scripts/tile-helsinki.sh "$MERIAN_HELSINKI_TILESET"; then
  passed=$((passed + 1))
else
  failed=$((failed + 1))
fi
# The 3 × 3 city of tests/e2e/lod_city.test.mjs, likewise.
if ./scripts/tile-city.sh 3 "$MERIAN_CITY_TILESET"; then
  passed=$((passed + 1))
else
  failed=$((failed + 1))
fi
t_tile=$(date +%s)

# --- C++ ----------------------------------------------------------------------------
mkdir -p "$MERIAN_BUILD_DIR/test-logs"
ctest_log=$MERIAN_BUILD_DIR/test-logs/ctest.log
ctest --test-dir "$MERIAN_BUILD_DIR" --output-on-failure -j 2 --timeout 600 2>&1 | tee "$ctest_log"
ctest_rc=${PIPESTATUS[0]}
# "100% tests passed, 0 tests failed out of 28"
summary=$(grep -E '[0-9]+ tests? failed out of [0-9]+' "$ctest_log" | tail -1)
if [ -n "$summary" ]; then
  c_failed=$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/' <<<"$summary")
  c_total=$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\2/' <<<"$summary")
  passed=$((passed + c_total - c_failed))
  failed=$((failed + c_failed))
elif [ "$ctest_rc" -ne 0 ] || ! grep -q 'No tests were found' "$ctest_log"; then
  failed=$((failed + 1))
fi
t_ctest=$(date +%s)

# --- JS -------------------------------------------------------------------------------
mapfile -t js_tests < <(find tests -name '*.test.mjs' -not -path '*/node_modules/*' | sort)
if [ ${#js_tests[@]} -gt 0 ]; then
  tap=$MERIAN_BUILD_DIR/test-logs/node.tap
  node_flags=()
  # --test-timeout exists from node 20.11; Debian 12's own node is 18.
  if node -e 'const [a,b]=process.versions.node.split(".").map(Number);process.exit(a>20||(a==20&&b>=11)?0:1)'; then
    node_flags+=(--test-timeout=600000)
  fi
  node --test "${node_flags[@]}" \
    --test-reporter=spec --test-reporter-destination=stdout \
    --test-reporter=tap --test-reporter-destination="$tap" \
    "${js_tests[@]}"
  node_rc=$?
  # The top-level summary is the last "# pass N" / "# fail N" pair of the TAP stream.
  n_pass=$(grep -E '^# pass [0-9]+' "$tap" | tail -1 | awk '{print $3}')
  n_fail=$(grep -E '^# fail [0-9]+' "$tap" | tail -1 | awk '{print $3}')
  n_skip=$(grep -E '^# skipped [0-9]+' "$tap" | tail -1 | awk '{print $3}')
  n_pass=${n_pass:-0}
  n_fail=${n_fail:-0}
  if [ "$node_rc" -ne 0 ] && [ "$n_fail" -eq 0 ]; then n_fail=1; fi  # crashed before reporting
  passed=$((passed + n_pass))
  failed=$((failed + n_fail))
  [ "${n_skip:-0}" -gt 0 ] && echo "test: ${n_skip} JS tests skipped"
fi
t_end=$(date +%s)

echo "test: times — build $((t_build - t0)) s, tiling $((t_tile - t_build)) s, ctest $((t_ctest - t_tile)) s, node $((t_end - t_ctest)) s, total $((t_end - t0)) s"
echo "${passed} passed, ${failed} failed"
[ "$failed" -eq 0 ]
