#!/usr/bin/env bash
# Tiler scale benchmark: Helsinki replicated N x N (merian-tiler replicate), tiled once per
# size with the default options and once with --lod1; per run buildings/s (report.json's
# in-process total, so process start is excluded), wall and CPU seconds and peak RSS
# (/usr/bin/time -v). Writes $BUILD/bench/tiler_scale.json and draws throughput and peak
# RSS against input size as $BUILD/bench/tiler_scale.svg.
#   usage: scripts/bench/tiler_scale.sh [N...]     (default: 1 3 9 19 40, about 0.6 k .. 1 M buildings)
#   MERIAN_BUILD_DIR (default: build)   where merian-tiler was built
#   SCALE_FLAGS (default: "default --lod1")  the option sets run per size ("default" = none)
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${MERIAN_BUILD_DIR:-build}
TILER=$BUILD/tiler/merian-tiler
[[ -x $TILER ]] || { echo "missing $TILER: cmake --build $BUILD --target merian-tiler" >&2; exit 1; }
SIZES=("$@")
[[ ${#SIZES[@]} -gt 0 ]] || SIZES=(1 3 9 19 40)
read -r -a FLAGSETS <<< "${SCALE_FLAGS:-default --lod1}"
OUT=$BUILD/bench
mkdir -p "$OUT"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

runs=()
for n in "${SIZES[@]}"; do
  city=$TMP/city-$n.osm.pbf
  "$TILER" replicate "$n" data/osm/Helsinki.osm.pbf "$city" 2>/dev/null
  for flags in "${FLAGSETS[@]}"; do
    args=()
    [[ $flags == default ]] || args=($flags)
    # the machine may be shared: its load is recorded next to each run
    load=$(cut -d' ' -f1 /proc/loadavg)
    /usr/bin/time -v "$TILER" "$city" -o "$TMP/out" -q --allow-shrink "${args[@]}" 2> "$TMP/time.txt" ||
      { cat "$TMP/time.txt" >&2; exit 1; }
    rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$TMP/time.txt")
    user=$(sed -n 's/.*User time (seconds): //p' "$TMP/time.txt")
    sys=$(sed -n 's/.*System time (seconds): //p' "$TMP/time.txt")
    runs+=("{\"n\":$n,\"flags\":\"$flags\",\"peak_rss_kb\":$rss,\"cpu_s\":$(awk "BEGIN{print $user + $sys}"),\"load\":$load,\"report\":$(cat "$TMP/out/report.json")}")
    echo "tiler_scale: ${n}x${n} $flags: rss ${rss} kB" >&2
    rm -rf "$TMP/out"
  done
  rm -f "$city"
done
printf '[%s]\n' "$(IFS=,; echo "${runs[*]}")" > "$TMP/runs.json"
node scripts/bench/tiler_scale_chart.mjs "$TMP/runs.json" "$OUT/tiler_scale.json" "$OUT/tiler_scale.svg"
