#!/usr/bin/env node
// Writes the field table of config/styles/README.md from the one style schema,
// client/src/style/style.schema.json, between the README's "generated" markers.
//   node scripts/style-readme.mjs          rewrite the table
//   node scripts/style-readme.mjs --check  exit 1 when the README is stale
// tests/client/style_readme.test.mjs runs the check.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const README = path.join(root, 'config/styles/README.md');
export const SCHEMA = path.join(root, 'client/src/style/style.schema.json');
export const BEGIN = '<!-- generated from client/src/style/style.schema.json by scripts/style-readme.mjs: edit the schema, not this table -->';
export const END = '<!-- end of generated table -->';

const resolve = (schema, s) => (s.$ref ? schema.definitions[s.$ref.split('/').pop()] : s);
const bound = (s) => {
  const lo = s.exclusiveMinimum ?? s.minimum;
  const loMark = s.exclusiveMinimum !== undefined ? '(' : '[';
  if (s.type === 'integer' && lo !== undefined && s.maximum !== undefined) return `integer ${lo}..${s.maximum}`;
  if (lo !== undefined && s.maximum !== undefined) return `${loMark}${lo}, ${s.maximum}]`;
  if (lo !== undefined) return `${s.exclusiveMinimum !== undefined ? '>' : '≥'} ${lo}`;
  return s.type === 'integer' ? 'integer' : 'number';
};
const count = (s) => (s.minItems === undefined && s.maxItems === undefined ? '' : s.minItems === s.maxItems ? `${s.minItems}` : s.maxItems === undefined ? `${s.minItems ?? 0} or more` : `${s.minItems ?? 0} to ${s.maxItems}`);

function rule(schema, raw) {
  if (raw.$ref === '#/definitions/colour') return 'colour';
  const s = resolve(schema, raw);
  if (s.enum) return `one of ${s.enum.map((e) => `\`${e}\``).join(', ')}`;
  if (s.type === 'string') return 'string';
  if (s.type === 'number' || s.type === 'integer') return bound(s);
  if (s.type === 'array') {
    const items = s.items ?? {};
    if (items.$ref === '#/definitions/colour') return `${count(s)} colours`.trim();
    const it = resolve(schema, items);
    if (it.type === 'number' || it.type === 'integer') {
      const b = bound(it);
      const plural = it.type === 'integer' ? 'integers' : 'numbers';
      return (b === 'number' || b === 'integer' ? `${count(s)} ${plural}` : `${count(s)} ${plural} ${b.startsWith('integer') ? b.slice(8) : `in ${b}`}`).trim();
    }
  }
  if (s.type === 'object') return 'object';
  return JSON.stringify(s.type ?? 'any');
}

// One row per field, depth first in the schema's order; optional fields say so.
export function table(schema) {
  const rows = ['| field | rule | meaning |', '|---|---|---|'];
  const walk = (s, prefix, required) => {
    for (const [k, raw] of Object.entries(s.properties ?? {})) {
      const field = prefix ? `${prefix}.${k}` : k;
      const sub = resolve(schema, raw);
      const optional = !(required ?? []).includes(k);
      const leaf = sub.type !== 'object' || !sub.properties;
      if (leaf || sub.description) {
        const def = sub.default !== undefined ? `, default ${JSON.stringify(sub.default)}` : '';
        const r = `${rule(schema, raw)}${optional ? ` (optional${def})` : ''}`;
        rows.push(`| \`${field}\` | ${r} | ${(raw.description ?? sub.description ?? '').replace(/\|/g, '\\|')} |`);
      }
      if (!leaf) walk(sub, field, sub.required);
    }
  };
  walk(schema, '', schema.required);
  return rows.join('\n');
}

export function render(readme, schema) {
  const a = readme.indexOf(BEGIN), b = readme.indexOf(END);
  if (a < 0 || b < a) throw new Error(`${README}: the markers of the generated table are missing`);
  return `${readme.slice(0, a + BEGIN.length)}\n${table(schema)}\n${readme.slice(b)}`;
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const readme = fs.readFileSync(README, 'utf8');
  const want = render(readme, JSON.parse(fs.readFileSync(SCHEMA, 'utf8')));
  if (process.argv.includes('--check')) {
    if (want !== readme) {
      console.error('config/styles/README.md is stale: run node scripts/style-readme.mjs');
      process.exit(1);
    }
  } else if (want !== readme) {
    fs.writeFileSync(README, want);
    console.log('wrote config/styles/README.md');
  }
}
