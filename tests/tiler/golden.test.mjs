// merian-tiler's output on small fixtures equals the golden files of
// tests/data/tiler/golden (tests/tiler/golden.mjs). After an intended change,
// `node scripts/update-golden.mjs` rewrites them and the diff is the review.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { tilerBin } from '../support/paths.mjs';
import { goldenCases, goldenPath, renderCase } from './golden.mjs';

const skip = existsSync(tilerBin) ? false : `no ${tilerBin}`;

// The first differing paths, so a failure says what changed.
function differences(a, b, at = '', out = []) {
  if (out.length >= 5) return out;
  if (typeof a !== typeof b || Array.isArray(a) !== Array.isArray(b) || (a === null) !== (b === null)) out.push(`${at}: ${JSON.stringify(a)?.slice(0, 80)} ≠ ${JSON.stringify(b)?.slice(0, 80)}`);
  else if (a && typeof a === 'object') {
    const keys = new Set([...Object.keys(a), ...Object.keys(b)]);
    if (Array.isArray(a) && a.length !== b.length) out.push(`${at}: length ${a.length} ≠ ${b.length}`);
    for (const k of keys) differences(a[k], b[k], `${at}/${k}`, out);
  } else if (a !== b) out.push(`${at}: ${JSON.stringify(a)} ≠ ${JSON.stringify(b)}`);
  return out;
}

for (const c of goldenCases) {
  const file = goldenPath(c);
  test(`golden ${path.relative(path.dirname(path.dirname(file)), file)}`, { skip }, () => {
    assert.ok(existsSync(file), `${file} is missing: node scripts/update-golden.mjs`);
    const want = readFileSync(file, 'utf8');
    const got = renderCase(c);
    if (got !== want) {
      const diff = differences(JSON.parse(got), JSON.parse(want)).join('\n  ');
      assert.fail(`${file} differs (got ≠ golden):\n  ${diff}\nIf the change is intended: node scripts/update-golden.mjs`);
    }
  });
}
