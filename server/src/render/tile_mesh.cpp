// A tile's .glb decoded (merian_tiles_io) into the runner's MeshData.
#include "tile_mesh.h"

#ifdef MERIAN_HAVE_TILES_IO
#include "merian/tile_reader.h"
#endif

namespace merian::render {
namespace {

#ifdef MERIAN_HAVE_TILES_IO
// MERIAN_npr_edges → the "edges" pass instance layout of MeshData::edges.
void append_edges(const DecodedPrimitive& p, std::vector<float>& out) {
  const size_t n = p.edge_info.size();
  out.reserve(out.size() + 13 * n);
  for (size_t e = 0; e < n; ++e) {
    const float* a = &p.positions[3 * p.edge_lines[2 * e]];
    const float* b = &p.positions[3 * p.edge_lines[2 * e + 1]];
    out.insert(out.end(), a, a + 3);
    out.insert(out.end(), b, b + 3);
    out.insert(out.end(), &p.edge_normals[6 * e], &p.edge_normals[6 * e] + 6);
    out.push_back(float(p.edge_info[e]));
  }
}
#endif


}  // namespace

Result<MeshData> load_tile_mesh(const std::string& path, bool shadow) {
#ifdef MERIAN_HAVE_TILES_IO
  auto tile = read_glb_file(path);
  if (!tile.ok()) {
    Result<MeshData> r;
    r.errors = tile.errors;
    if (r.errors.empty()) r.errors.push_back(path + ": cannot decode");
    return r;
  }
  MeshData m;
  std::vector<DecodedPrimitive> prims = tile.value->primitives;
  if (shadow) prims = {tile.value->shadow_volume};
  for (const auto& p : prims) {
    const uint32_t base = uint32_t(m.positions.size() / 3);
    const size_t n = p.positions.size() / 3;
    if (p.normals.size() != n * 3 || (!p.feature_ids.empty() && p.feature_ids.size() != n))
      return Result<MeshData>::failure(path + ": primitive attributes of different lengths");
    m.positions.insert(m.positions.end(), p.positions.begin(), p.positions.end());
    m.normals.insert(m.normals.end(), p.normals.begin(), p.normals.end());
    for (uint32_t f : p.feature_ids) m.feature_ids.push_back(float(f));
    if (p.feature_ids.empty()) m.feature_ids.resize(m.positions.size() / 3, 0.0f);
    for (uint32_t i : p.indices) {
      if (i >= n) return Result<MeshData>::failure(path + ": index " + std::to_string(i) + " out of range");
      m.indices.push_back(base + i);
    }
    append_edges(p, m.edges);
  }
  return Result<MeshData>::success(std::move(m));
#else
  return Result<MeshData>::failure(path + ": built without merian_tiles_io, cannot decode tiles");
#endif
}

}  // namespace merian::render
