// config/styles/README.md's field table is generated from the style schema
// (scripts/style-readme.mjs): a stale README fails here.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { README, SCHEMA, render, table } from '../../scripts/style-readme.mjs';

const schema = JSON.parse(fs.readFileSync(SCHEMA, 'utf8'));

test('the README table is the one generated from the schema', () => {
  const readme = fs.readFileSync(README, 'utf8');
  assert.equal(readme, render(readme, schema), 'stale: run node scripts/style-readme.mjs');
});

test('every schema field has a row, and a changed rule changes the table', () => {
  const rows = table(schema).split('\n');
  for (const k of Object.keys(schema.properties.strokes.properties)) assert.ok(rows.some((r) => r.startsWith(`| \`strokes.${k}\``)), k);
  const changed = structuredClone(schema);
  changed.properties.strokes.properties.width.maximum = 32;
  assert.notEqual(table(changed), table(schema));
  assert.ok(table(changed).includes('| `strokes.width` | (0, 32] |'));
});
