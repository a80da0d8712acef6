// client/src/core/roof_colours.js: the roof colour attribute from surface tags and
// the roof_colour property (docs/rendering.md "Roof colours").
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parseHexColour, roofColourAttribute } from '../../client/src/core/roof_colours.js';

test('hex colours; anything else is none', () => {
  assert.deepEqual(parseHexColour('#b4c9b3'), [180, 201, 179]);
  assert.deepEqual(parseHexColour('#FF0000'), [255, 0, 0]);
  for (const bad of ['', 'red', '#fff', '#12345g', null, 7]) assert.equal(parseHexColour(bad), null, String(bad));
});

test('roof vertices of a coloured feature get its colour, alpha 255; the rest zeros', () => {
  const content = {
    // feature 0: roof colour; feature 1: none; feature 2: unreadable
    featureIds: Float32Array.from([0, 0, 0, 1, 1, 2]),
    surfaces: Uint8Array.from([2, 1, 0, 2, 2, 2]),
    propertyTable: { properties: { roof_colour: ['#102030', '', 'tiles'] } },
  };
  const a = roofColourAttribute(content);
  assert.deepEqual([...a.subarray(0, 4)], [16, 32, 48, 255]);
  assert.deepEqual([...a.subarray(4)], new Array(20).fill(0), 'wall, ground, uncoloured and unreadable: zeros');
});

test('tiles without surface tags or the property give no attribute', () => {
  assert.equal(roofColourAttribute({ featureIds: new Float32Array(3), surfaces: null, propertyTable: { properties: { roof_colour: [''] } } }), null);
  assert.equal(roofColourAttribute({ featureIds: new Float32Array(3), surfaces: new Uint8Array(3), propertyTable: null }), null);
});
