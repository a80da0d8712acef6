#!/usr/bin/env bash
# Prepares a Debian 12 machine and builds merian into build/. Idempotent and quick
# when nothing is missing: Debian packages only if dpkg says they are absent,
# `npm ci` only when node_modules is missing or out of date with package-lock.json,
# then an incremental CMake/Ninja build.
#   MERIAN_BUILD_DIR  build directory (default build/)
#   MERIAN_JOBS       parallel build jobs (default 2)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ROOT=$PWD
BUILD_DIR=${MERIAN_BUILD_DIR:-$ROOT/build}
JOBS=${MERIAN_JOBS:-2}

say() { printf 'setup: %s\n' "$*"; }

# --- Debian packages ------------------------------------------------------------
DEBS=(
  # toolchain (ccache makes a rebuild in a fresh clone of the same sources quick)
  cmake ninja-build g++ pkg-config git ccache
  # tiler: geometry, formats, projections
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libeigen3-dev libglm-dev
  libdraco-dev libtinygltf-dev libstb-dev nlohmann-json3-dev
  libgeographiclib-dev libgdal-dev
  libosmium2-dev libprotozero-dev zlib1g-dev libbz2-dev libexpat1-dev liblz4-dev
  # manifest.json: SHA-256 of inputs and outputs (OpenSSL's libcrypto)
  libssl-dev
  # server and thumbnails; glslangValidator checks every shader at build time
  libosmesa6-dev glslang-tools libvalijson-dev
  # tests and benchmarks; PostgreSQL + PostGIS for the PostGIS input test
  libgtest-dev libbenchmark-dev postgresql postgresql-15-postgis-3
  # the Slurm test starts a single-node cluster (scripts/slurm, tests/tiler/slurm.test.mjs)
  slurm-wlm munge
  # browser tests: Debian's Chromium (never a downloaded browser) and a font
  chromium fonts-dejavu-core
)
missing=()
for p in "${DEBS[@]}"; do
  if [ "$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null)" != installed ]; then missing+=("$p"); fi
done
# node may come from elsewhere (with its own npm): keep it, add Debian's only if absent.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  say "installing Debian packages: ${missing[*]}"
  SUDO=
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
node_major=$(node -p 'process.versions.node.split(".")[0]')
if [ "$node_major" -lt 18 ]; then
  echo "setup: node $(node --version) is too old; merian's tests need node 18 or later" >&2
  exit 1
fi

# --- npm packages (exact versions from package-lock.json) ---------------------------
lock_sum=$(cat package.json package-lock.json | sha256sum | cut -d' ' -f1)
stamp=node_modules/.merian-setup-stamp
need_npm=0
if [ ! -d node_modules ]; then
  need_npm=1
elif [ -f "$stamp" ]; then
  [ "$(cat "$stamp")" = "$lock_sum" ] || need_npm=1
elif ! npm ls --all >/dev/null 2>&1; then
  need_npm=1  # no stamp (installed by hand): trust it only if npm finds the tree complete
fi
if [ $need_npm -eq 1 ]; then
  say "npm ci"
  npm ci --no-audit --no-fund --loglevel=error
fi
echo "$lock_sum" > "$stamp"

# --- build ----------------------------------------------------------------------------
# Compiles go through ccache, with paths taken relative to the clone, so that a second
# clone of the same sources (a CI checkout) reuses the objects of the first.
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$ROOT}
fi
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  say "configuring $BUILD_DIR"
  cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
fi
say "building ($JOBS jobs)"
cmake --build "$BUILD_DIR" -j "$JOBS"
