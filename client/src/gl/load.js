// Fetches shaders/passes.json and every shader file it names (served at /shaders/).
export async function loadPassGraph(base = '/shaders/', doFetch = (...a) => globalThis.fetch(...a)) {
  const root = base.endsWith('/') ? base : `${base}/`;
  const get = async (file) => {
    const res = await doFetch(`${root}${file}`);
    if (!res.ok) throw new Error(`${root}${file}: HTTP ${res.status}`);
    return res.text();
  };
  let passGraph;
  try {
    passGraph = JSON.parse(await get('passes.json'));
  } catch (err) {
    throw new Error(`passes.json: ${err.message}`);
  }
  const files = new Set();
  for (const p of passGraph.passes || []) { files.add(p.vertex); files.add(p.fragment); }
  const shaderSources = {};
  await Promise.all([...files].map(async (f) => { shaderSources[f] = await get(f); }));
  return { passGraph, shaderSources };
}
