// Checks shaders/passes.json before the runner builds anything: first against
// shaders/passes.schema.json (client/src/core/json_schema.js), then what a schema
// cannot say — every target a pass names exists, a uniform scaled by the scene has a scene_scale. The twin of parse_pass_graph in
// server/src/render/pass_graph.cpp: same order, same reasons (tests/data/passes/broken.json
// runs both). No GL. Returns the reason of the first failure, or null.
import { schemaFailure } from '../core/json_schema.js';

// Members in the order nlohmann::json iterates them (sorted by name), so that the
// first failure reported is the C++ runner's too.
const sortedEntries = (o) => Object.entries(o ?? {}).sort(([a], [b]) => (a < b ? -1 : a > b ? 1 : 0));

export function passGraphFailure(graph, schema) {
  const failure = schemaFailure(schema, graph);
  if (failure !== null) return `passes.json: ${failure}`;
  const names = new Set(Object.keys(graph.targets));
  const unknown = (where, target) => `passes.json: ${where}: unknown target '${target}'`;
  if (graph.picking !== undefined && !names.has(graph.picking)) return unknown('/picking', graph.picking);
  for (const [i, p] of graph.passes.entries()) {
    const where = `/passes/${i}`;
    for (const [u, target] of sortedEntries(p.inputs)) if (!names.has(target)) return unknown(`${where}/inputs/${u}`, target);
    for (const [k, out] of p.outputs.entries()) if (out !== 'screen' && !names.has(out)) return unknown(`${where}/outputs/${k}`, out);
    if (p.depth_stencil !== undefined && !names.has(p.depth_stencil)) return unknown(`${where}/depth_stencil`, p.depth_stencil);
    for (const [k] of sortedEntries(p.clear)) {
      if (k !== 'depth' && k !== 'stencil' && !names.has(k)) return unknown(`${where}/clear/${k}`, k);
    }
    for (const [u, spec] of sortedEntries(p.uniforms)) {
      if (spec.scale === 'scene' && graph.scene_scale === undefined) return `passes.json: ${where}/uniforms/${u}/scale: no scene_scale to scale by`;
    }
  }
  return null;
}
