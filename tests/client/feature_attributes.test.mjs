// client/src/style/feature_attributes.js: the style colour and flag bytes per vertex that
// a feature style gives a tile (docs/styling.md "In the passes");
// tests/server/render_scene.test.cpp draws the C++ twin's bytes.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { compileFeatureStyle } from '../../client/src/style/feature_style.js';
import { featureAttributes } from '../../client/src/style/feature_attributes.js';

// feature 0: a church with a red roof tag; 1: a house without; 2: a shed
const content = {
  positions: new Float32Array(3 * 6),
  featureIds: Float32Array.from([0, 0, 0, 1, 1, 2]),
  surfaces: Uint8Array.from([2, 1, 0, 2, 1, 2]),
  propertyTable: { properties: { roof_colour: ['#ff0000', '', ''], building: ['church', 'house', 'shed'] } },
};
const compile = (f) => {
  const c = compileFeatureStyle(f, 't');
  assert.ok(c.ok, c.errors && c.errors.join('; '));
  return c.style;
};

test('roofColor on roof vertices where it is set, color elsewhere; alpha is the weight', () => {
  const a = featureAttributes(content, compile({
    roofColor: { conditions: [["${roof_colour} !== ''", 'color(${roof_colour}, 0.5)']] },
    color: { conditions: [["${building} === 'church'", "color('#0000ff')"], ['true', "color('white', 0)"]] },
  }));
  const px = (i) => [...a.colours.subarray(4 * i, 4 * i + 4)];
  assert.deepEqual(px(0), [255, 0, 0, 128], 'the church roof: its roof colour, half weight');
  assert.deepEqual(px(1), [0, 0, 255, 255], 'the church wall: color');
  assert.deepEqual(px(2), [0, 0, 255, 255], 'the church ground: color');
  assert.deepEqual(px(3), [255, 255, 255, 0], 'the house roof: no roof colour, color with weight 0');
  assert.deepEqual([...a.flags].filter((_, i) => i % 4 === 0), [255, 255, 255, 255, 255, 255], 'all shown');
  assert.deepEqual(a.errors, []);
});

test('show false clears the flag of every vertex of the feature', () => {
  const a = featureAttributes(content, compile({ show: "${building} !== 'shed'" }));
  assert.deepEqual([...a.flags].filter((_, i) => i % 4 === 0), [255, 255, 255, 255, 255, 0]);
  assert.deepEqual([...a.colours], new Array(24).fill(0), 'no colour rule: the palette');
});

test('a feature whose evaluation fails keeps the defaults and the failure is reported', () => {
  const a = featureAttributes(content, compile({ color: "${building} === 'house' ? color(${roof_colour}) : color('red')" }));
  assert.deepEqual([...a.colours.subarray(12, 16)], [0, 0, 0, 0], 'the house: palette');
  assert.deepEqual([...a.colours.subarray(0, 4)], [255, 0, 0, 255]);
  assert.deepEqual(a.errors, ["feature 1: style \"t\": features.color: color(): not a CSS colour: ''"]);
});
