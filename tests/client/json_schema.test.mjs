// client/src/core/json_schema.js: the keywords the style schema needs beyond the pass
// schema's (exclusiveMinimum, nested if/then/else), and the deepest failure it reports.
import test from 'node:test';
import assert from 'node:assert/strict';
import { schemaErrors, schemaFailure } from '../../client/src/core/json_schema.js';

test('exclusiveMinimum refuses the bound itself and below, accepts above', () => {
  const s = { type: 'number', exclusiveMinimum: 0 };
  assert.equal(schemaFailure(s, 0), ': must be greater than 0, is 0');
  assert.equal(schemaFailure(s, -1), ': must be greater than 0, is -1');
  assert.equal(schemaFailure(s, 1e-9), null);
});

test('nested if/then/else picks the branch of the first condition that holds', () => {
  const s = {
    type: 'object',
    if: { required: ['n'], properties: { n: { maximum: 1 } } },
    then: { properties: { a: { type: 'string' } } },
    else: { if: { required: ['n'], properties: { n: { maximum: 2 } } }, then: { properties: { a: { type: 'number' } } } },
  };
  assert.equal(schemaFailure(s, { n: 1, a: 'x' }), null);
  assert.equal(schemaFailure(s, { n: 1, a: 3 }), '/a: must be of type string, is number');
  assert.equal(schemaFailure(s, { n: 2, a: 3 }), null);
  assert.equal(schemaFailure(s, { n: 2, a: 'x' }), '/a: must be of type number, is string');
  assert.equal(schemaFailure(s, { n: 5, a: 'anything' }), null);
  assert.equal(schemaFailure(s, { a: 1 }), null, 'no n: neither branch');
});

test('the deepest failure is the one reported; its parents are in schemaErrors', () => {
  const s = { type: 'object', properties: { c: { type: 'array', items: { maximum: 1 } } }, required: ['c'] };
  assert.equal(schemaFailure(s, { c: [0, 2] }), '/c/1: must be at most 1, is 2');
  assert.equal(schemaErrors(s, {}).length, 1);
});
