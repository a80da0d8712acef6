// Where things are, for every JS test and script: one place so that tests run the
// same against build/ (the setup script's) or another build dir (MERIAN_BUILD_DIR).
//   MERIAN_BUILD_DIR         build directory (default <repo>/build)
//   MERIAN_SERVER_BIN        merian-server executable (default <build>/server/merian-server)
//   MERIAN_TILER_BIN         merian-tiler executable (default <build>/tiler/merian-tiler)
//   MERIAN_HELSINKI_TILESET  tiled Helsinki (default <build>/test-data/helsinki)
//   MERIAN_CITY_TILESET      Helsinki replicated 3 × 3, tiled (default <build>/test-data/city3)
import { existsSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const repoRoot = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');

export const buildDir = path.resolve(repoRoot, process.env.MERIAN_BUILD_DIR || 'build');

// First existing candidate, else the first (so error messages name the expected path).
function pick(envName, candidates) {
  if (process.env[envName]) return path.resolve(repoRoot, process.env[envName]);
  return candidates.find((p) => existsSync(p)) ?? candidates[0];
}

export const serverBin = pick('MERIAN_SERVER_BIN', [
  path.join(buildDir, 'server', 'merian-server'),
  path.join(buildDir, 'merian-server'),
  path.join(buildDir, 'bin', 'merian-server'),
]);

export const tilerBin = pick('MERIAN_TILER_BIN', [
  path.join(buildDir, 'tiler', 'merian-tiler'),
  path.join(buildDir, 'merian-tiler'),
  path.join(buildDir, 'bin', 'merian-tiler'),
]);

export function helsinkiTileset() {
  return path.resolve(repoRoot,
    process.env.MERIAN_HELSINKI_TILESET || path.join(buildDir, 'test-data', 'helsinki'));
}

// True when the Helsinki tileset has been tiled; tests that need it can skip otherwise
// (the test script always tiles it first, so in CI it is there).
export function haveHelsinki() {
  return existsSync(path.join(helsinkiTileset(), 'tileset.json'));
}

// Helsinki replicated 3 × 3 and tiled (scripts/tile-city.sh 3, which scripts/test.sh runs).
export function cityTileset() {
  return path.resolve(repoRoot, process.env.MERIAN_CITY_TILESET || path.join(buildDir, 'test-data', 'city3'));
}
