#!/usr/bin/env bash
# Sets up, tiles the Helsinki extract and serves it with the viewer:
#   ./scripts/demo.sh            then open http://127.0.0.1:8080/?tileset=helsinki
#   PORT=9000 ./scripts/demo.sh  another port (HOST likewise; loopback by default)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export MERIAN_BUILD_DIR=${MERIAN_BUILD_DIR:-$PWD/build}
HOST=${HOST:-127.0.0.1}
PORT=${PORT:-8080}
./scripts/setup.sh
./scripts/tile-helsinki.sh "$MERIAN_BUILD_DIR/data/helsinki"
echo
echo "Viewer:    http://$HOST:$PORT/?tileset=helsinki"
echo "Thumbnail: http://$HOST:$PORT/thumbnail.png?tileset=helsinki&lon=24.9445&lat=60.1605&height=700&heading=10&pitch=-35&w=1024&h=640"
echo "(Ctrl-C stops the server)"
exec "$MERIAN_BUILD_DIR/server/merian-server" --host "$HOST" --port "$PORT" \
  --tileset "helsinki=$MERIAN_BUILD_DIR/data/helsinki"
