// Rewrites the golden outputs of tests/data/tiler/golden (tests/tiler/golden.mjs)
// with the built merian-tiler; run after a change to the tiles is intended, and
// review the diff.
//   node scripts/update-golden.mjs      (MERIAN_BUILD_DIR / MERIAN_TILER_BIN as for the tests)
import { mkdirSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { goldenCases, goldenDir, goldenPath, renderCase } from '../tests/tiler/golden.mjs';

rmSync(goldenDir, { recursive: true, force: true });  // cases that were dropped go too
for (const c of goldenCases) {
  const file = goldenPath(c);
  mkdirSync(path.dirname(file), { recursive: true });
  writeFileSync(file, renderCase(c));
  console.log(`update-golden: ${path.relative(process.cwd(), file)}`);
}
console.log(`update-golden: ${goldenCases.length} cases in ${readdirSync(goldenDir).length} inputs`);
