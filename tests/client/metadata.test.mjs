// client/src/core/metadata.js beyond merian's own columns: every property type the
// 3D Metadata binary table format defines that the reader claims to support.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { decodePropertyTable } from '../../client/src/core/metadata.js';

// Packs columns (Uint8Arrays) into one BIN buffer and bufferViews, 8-byte aligned.
function pack(columns) {
  const views = [];
  let total = 0;
  for (const c of columns) { views.push({ buffer: 0, byteOffset: total, byteLength: c.byteLength }); total = (total + c.byteLength + 7) & ~7; }
  const bin = new Uint8Array(total);
  columns.forEach((c, i) => bin.set(c, views[i].byteOffset));
  return { views, bin };
}
const bytes = (T, values) => new Uint8Array(T.from(values).buffer);

test('SCALAR, VEC3, BOOLEAN, ENUM, fixed and variable arrays, UINT64, noData/default, offset/scale', () => {
  const cols = [
    bytes(Uint16Array, [1, 2, 65535]), // 0 u16 with noData 65535
    bytes(Float64Array, [1, 2, 3, 4, 5, 6, 7, 8, 9]), // 1 vec3 f64
    new Uint8Array([0b101]), // 2 booleans 1,0,1
    bytes(Uint8Array, [0, 1, 0]), // 3 enum
    bytes(Int32Array, [1, 2, 3, 4, 5, 6]), // 4 fixed arrays of 2
    bytes(Int8Array, [9, 8, 7, 6]), // 5 variable arrays values
    bytes(Uint32Array, [0, 1, 1, 4]), // 6 array offsets (rows: [9], [], [8,7,6])
    bytes(BigUint64Array, [1n, 2n ** 60n, 3n]), // 7 u64
    bytes(Uint8Array, [0, 100, 255]), // 8 scaled u8
    new TextEncoder().encode('abc'), // 9 string array values
    bytes(Uint8Array, [0, 1, 2, 3]), // 10 string offsets (UINT8)
    bytes(Uint32Array, [0, 1, 2, 3]), // 11 array offsets for the string arrays
  ];
  const { views, bin } = pack(cols);
  const json = {
    bufferViews: views,
    extensions: { EXT_structural_metadata: {
      schema: {
        enums: { roof: { valueType: 'UINT8', values: [{ name: 'flat', value: 0 }, { name: 'gabled', value: 1 }] } },
        classes: { c: { properties: {
          u16: { type: 'SCALAR', componentType: 'UINT16', noData: 65535, default: 0 },
          v3: { type: 'VEC3', componentType: 'FLOAT64' },
          b: { type: 'BOOLEAN' },
          e: { type: 'ENUM', enumType: 'roof' },
          fixed: { type: 'SCALAR', componentType: 'INT32', array: true, count: 2 },
          varr: { type: 'SCALAR', componentType: 'INT8', array: true },
          big: { type: 'SCALAR', componentType: 'UINT64' },
          scaled: { type: 'SCALAR', componentType: 'UINT8', normalized: true, scale: 0.5, offset: 1 },
          strs: { type: 'STRING', array: true },
        } } },
      },
      propertyTables: [{ class: 'c', count: 3, properties: {
        u16: { values: 0 }, v3: { values: 1 }, b: { values: 2 }, e: { values: 3 }, fixed: { values: 4 },
        varr: { values: 5, arrayOffsets: 6, arrayOffsetType: 'UINT32' }, big: { values: 7 }, scaled: { values: 8 },
        strs: { values: 9, stringOffsets: 10, stringOffsetType: 'UINT8', arrayOffsets: 11 },
      } }],
    } },
  };
  const r = decodePropertyTable(json, bin, 0, 't');
  assert.ok(r.ok, r.error);
  const p = r.value.properties;
  assert.deepEqual(p.u16, [1, 2, 0]);
  assert.deepEqual(p.v3, [[1, 2, 3], [4, 5, 6], [7, 8, 9]]);
  assert.deepEqual(p.b, [true, false, true]);
  assert.deepEqual(p.e, ['flat', 'gabled', 'flat']);
  assert.deepEqual(p.fixed, [[1, 2], [3, 4], [5, 6]]);
  assert.deepEqual(p.varr, [[9], [], [8, 7, 6]]);
  assert.deepEqual(p.big, [1, 2n ** 60n, 3]);
  assert.deepEqual(p.scaled, [1, 51, 128.5]);
  assert.deepEqual(p.strs, [['a'], ['b'], ['c']]);

  // Broken: offsets running backwards, unknown class, unknown type.
  const bad = structuredClone(json);
  bad.extensions.EXT_structural_metadata.propertyTables[0].properties.varr.arrayOffsets = 5;
  assert.match(decodePropertyTable(bad, bin, 0, 't').error, /varr arrayOffsets: offsets decrease|hold fewer/);
  const noClass = structuredClone(json);
  noClass.extensions.EXT_structural_metadata.propertyTables[0].class = 'x';
  assert.match(decodePropertyTable(noClass, bin, 0, 't').error, /class x not in the schema/);
  const badType = structuredClone(json);
  badType.extensions.EXT_structural_metadata.schema.classes.c.properties.b.type = 'QUAT';
  assert.match(decodePropertyTable(badType, bin, 0, 't').error, /type QUAT unsupported/);
  assert.match(decodePropertyTable(json, bin, 5, 't').error, /propertyTables\[5\]: does not exist/);
});

test('a property left out of the table reads as its class default on every row; without a default it stays absent', () => {
  const { views, bin } = pack([new TextEncoder().encode('way/1way/2'), bytes(Uint32Array, [0, 5, 10])]);
  const json = {
    bufferViews: views,
    extensions: { EXT_structural_metadata: {
      schema: { classes: { building: { properties: {
        source_id: { type: 'STRING', required: true },
        name: { type: 'STRING', noData: '', default: '' },
        levels: { type: 'SCALAR', componentType: 'INT16', noData: -1, default: -1 },
        note: { type: 'STRING' },
      } } } },
      propertyTables: [{ class: 'building', count: 2, properties: { source_id: { values: 0, stringOffsets: 1 } } }],
    } },
  };
  const r = decodePropertyTable(json, bin, 0, 't');
  assert.ok(r.ok, r.error);
  assert.deepEqual(r.value.properties, { source_id: ['way/1', 'way/2'], name: ['', ''], levels: [-1, -1] });
});
