// A JSON Schema (draft 7) validator for the keywords merian's schemas use
// (shaders/passes.schema.json): type, enum, const, properties, required,
// additionalProperties, propertyNames, minProperties, maxProperties, items,
// minItems, maxItems, minimum, maximum, exclusiveMinimum, pattern, allOf, if/then/else and local
// $ref to #/definitions. A schema using any other keyword is refused, so a
// schema can never say more than this file checks. Runs in node and the browser;
// the C++ runner checks the same schemas with valijson (server/src/render/pass_schema.cpp).

const ANNOTATIONS = new Set(['$schema', '$comment', '$id', 'title', 'description', 'definitions', 'default', 'examples']);
const KEYWORDS = new Set(['type', 'enum', 'const', 'properties', 'required', 'additionalProperties', 'propertyNames',
  'minProperties', 'maxProperties', 'items', 'minItems', 'maxItems', 'minimum', 'maximum', 'exclusiveMinimum', 'pattern', 'allOf',
  'if', 'then', 'else', '$ref']);

// RFC 6901 escaping of one pointer segment.
const segment = (k) => String(k).replace(/~/g, '~0').replace(/\//g, '~1');

function typeOf(v) {
  if (v === null) return 'null';
  if (Array.isArray(v)) return 'array';
  return typeof v; // 'object', 'number', 'string', 'boolean'
}

function hasType(v, t) {
  if (t === 'integer') return typeof v === 'number' && Number.isInteger(v);
  return typeOf(v) === t;
}

function equal(a, b) {
  if (typeOf(a) !== typeOf(b)) return false;
  if (Array.isArray(a)) return a.length === b.length && a.every((x, i) => equal(x, b[i]));
  if (a && typeof a === 'object') {
    const ka = Object.keys(a), kb = Object.keys(b);
    return ka.length === kb.length && ka.every((k) => k in b && equal(a[k], b[k]));
  }
  return a === b;
}

// Every failure of `value` against `schema`: [{path: JSON pointer, message}].
export function schemaErrors(rootSchema, value) {
  const errors = [];
  const resolve = (ref) => {
    const m = /^#\/definitions\/([^/]+)$/.exec(ref);
    const target = m && rootSchema.definitions && rootSchema.definitions[m[1]];
    if (!target) throw new Error(`schema: $ref ${ref} is not a #/definitions entry`);
    return target;
  };
  // Returns true when v conforms; pushes failures only when `report`.
  const check = (schema, v, path, report) => {
    if (schema === true) return true;
    if (schema === false) {
      if (report) errors.push({ path, message: 'nothing is allowed here' });
      return false;
    }
    for (const k of Object.keys(schema)) {
      if (!KEYWORDS.has(k) && !ANNOTATIONS.has(k)) throw new Error(`schema: keyword ${k} is not supported`);
    }
    let ok = true;
    const fail = (p, message) => {
      ok = false;
      if (report) errors.push({ path: p, message });
    };
    if (schema.$ref !== undefined && !check(resolve(schema.$ref), v, path, report)) ok = false;
    if (schema.type !== undefined) {
      const types = Array.isArray(schema.type) ? schema.type : [schema.type];
      if (!types.some((t) => hasType(v, t))) {
        fail(path, `must be of type ${types.join(' or ')}, is ${typeOf(v)}`);
        return false; // the other keywords say nothing useful about the wrong type
      }
    }
    if (schema.enum !== undefined && !schema.enum.some((e) => equal(e, v))) {
      fail(path, `must be one of ${schema.enum.map((e) => JSON.stringify(e)).join(', ')}, is ${JSON.stringify(v)}`);
    }
    if (schema.const !== undefined && !equal(schema.const, v)) fail(path, `must be ${JSON.stringify(schema.const)}, is ${JSON.stringify(v)}`);
    if (typeof v === 'string' && schema.pattern !== undefined && !new RegExp(schema.pattern, 'u').test(v)) {
      fail(path, `must match ${schema.pattern}, is ${JSON.stringify(v)}`);
    }
    if (typeof v === 'number') {
      if (schema.minimum !== undefined && v < schema.minimum) fail(path, `must be at least ${schema.minimum}, is ${v}`);
      if (schema.maximum !== undefined && v > schema.maximum) fail(path, `must be at most ${schema.maximum}, is ${v}`);
      if (schema.exclusiveMinimum !== undefined && v <= schema.exclusiveMinimum) fail(path, `must be greater than ${schema.exclusiveMinimum}, is ${v}`);
    }
    if (Array.isArray(v)) {
      if (schema.minItems !== undefined && v.length < schema.minItems) fail(path, `must have at least ${schema.minItems} items, has ${v.length}`);
      if (schema.maxItems !== undefined && v.length > schema.maxItems) fail(path, `must have at most ${schema.maxItems} items, has ${v.length}`);
      if (schema.items !== undefined) {
        v.forEach((x, i) => { if (!check(schema.items, x, `${path}/${i}`, report)) ok = false; });
      }
    }
    if (typeOf(v) === 'object') {
      const keys = Object.keys(v);
      if (schema.minProperties !== undefined && keys.length < schema.minProperties) fail(path, `must have at least ${schema.minProperties} members, has ${keys.length}`);
      if (schema.maxProperties !== undefined && keys.length > schema.maxProperties) fail(path, `must have at most ${schema.maxProperties} members, has ${keys.length}`);
      for (const r of schema.required ?? []) if (!(r in v)) fail(path, `must have member ${JSON.stringify(r)}`);
      const props = schema.properties ?? {};
      for (const k of keys) {
        const p = `${path}/${segment(k)}`;
        if (schema.propertyNames !== undefined && !check(schema.propertyNames, k, path, false)) fail(path, `member name ${JSON.stringify(k)} is not allowed`);
        if (k in props) {
          if (!check(props[k], v[k], p, report)) ok = false;
        } else if (schema.additionalProperties === false) {
          fail(path, `member ${JSON.stringify(k)} is not allowed`);
        } else if (schema.additionalProperties !== undefined) {
          if (!check(schema.additionalProperties, v[k], p, report)) ok = false;
        }
      }
    }
    for (const sub of schema.allOf ?? []) if (!check(sub, v, path, report)) ok = false;
    if (schema.if !== undefined) {
      const branch = check(schema.if, v, path, false) ? schema.then : schema.else;
      if (branch !== undefined && !check(branch, v, path, report)) ok = false;
    }
    return ok;
  };
  check(rootSchema, value, '', true);
  return errors;
}

// The deepest failure ("<pointer>: <reason>"), or null when value conforms. The
// deepest one says what is wrong; its parents only that something below is.
export function schemaFailure(schema, value) {
  const errors = schemaErrors(schema, value);
  if (errors.length === 0) return null;
  const depth = (p) => (p === '' ? 0 : p.split('/').length);
  const deepest = errors.reduce((a, b) => (depth(b.path) > depth(a.path) ? b : a));
  return `${deepest.path}: ${deepest.message}`;
}
