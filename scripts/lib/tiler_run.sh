# Sourced by the scripts that tile a bundled input with the built merian-tiler
# (tile-helsinki.sh, tile-city.sh): where the tiler is, when an output is
# current, and a run whose log is shown only when it fails.
BUILD_DIR=${MERIAN_BUILD_DIR:-$PWD/build}
TILER=${MERIAN_TILER_BIN:-$BUILD_DIR/tiler/merian-tiler}

# require_tiler NAME: exits 1 naming the missing binary.
require_tiler() {
  if [ ! -x "$TILER" ]; then
    echo "$1: $TILER is not built" >&2
    exit 1
  fi
}

# up_to_date OUT INPUT: OUT/tileset.json is newer than both the input and the tiler.
up_to_date() {
  [ -f "$1/tileset.json" ] && [ "$1/tileset.json" -nt "$2" ] && [ "$1/tileset.json" -nt "$TILER" ]
}

# run_logged NAME WHAT CMD...: runs CMD with its output in a temp log that is
# printed (and the run refused, exit 1) only when CMD fails.
run_logged() {
  local name=$1 what=$2 log
  shift 2
  log=$(mktemp)
  if ! "$@" >>"$log" 2>&1; then
    cat "$log" >&2
    rm -f "$log"
    echo "$name: merian-tiler failed on $what" >&2
    exit 1
  fi
  rm -f "$log"
}
