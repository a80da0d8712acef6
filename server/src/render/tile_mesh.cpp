// A tile's .glb decoded (merian_tiles_io) into the runner's MeshData.
#include "tile_mesh.h"

#include "feature_attributes.h"
#include "merian/tile_reader.h"

namespace merian::render {
namespace {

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

}  // namespace

namespace {

// Primitives merged into one mesh; with a feature style its attributes too.
Result<MeshData> merge(const std::string& path, const std::vector<DecodedPrimitive>& prims,
                       const nlohmann::json& properties, const style::FeatureStyle* features) {
  MeshData m;
  Result<MeshData> out;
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
    // façade parameters: per vertex when every primitive so far had them; the feature
    // records of the first (a tile has one primitive, docs/tile-format.md)
    if (p.facade.size() == 8 * n && m.facade.size() == 8 * size_t(base)) m.facade.insert(m.facade.end(), p.facade.begin(), p.facade.end());
    if (m.facade_features.empty()) m.facade_features = p.facade_features;
    // surface tags: one per vertex when every primitive so far had them
    if (p.surfaces.size() == n && m.surfaces.size() == base) m.surfaces.insert(m.surfaces.end(), p.surfaces.begin(), p.surfaces.end());
    if (features) {
      FeatureAttributes a = feature_attributes(n, p.surfaces, p.feature_ids, properties, *features);
      m.style_colours.insert(m.style_colours.end(), a.colours.begin(), a.colours.end());
      m.style_flags.insert(m.style_flags.end(), a.flags.begin(), a.flags.end());
      for (auto& e : a.errors) out.warnings.push_back(path + ": " + e);
    }
  }
  out.value = std::move(m);
  return out;
}

}  // namespace

Result<TileMeshes> load_tile_meshes(const std::string& path, const style::FeatureStyle* features) {
  auto tile = read_glb_file(path);
  if (!tile.ok()) {
    Result<TileMeshes> r;
    r.errors = tile.errors;
    if (r.errors.empty()) r.errors.push_back(path + ": cannot decode");
    return r;
  }
  const nlohmann::json none;
  const auto& props = tile.value->properties;
  const nlohmann::json& table = props.is_object() && props.contains("properties") ? props["properties"] : none;
  auto mesh = merge(path, tile.value->primitives, table, features);
  if (!mesh.ok()) return Result<TileMeshes>::failure(mesh.errors[0]);
  auto shadow = merge(path, {tile.value->shadow_volume}, none, nullptr);
  if (!shadow.ok()) return Result<TileMeshes>::failure(shadow.errors[0]);
  auto out = Result<TileMeshes>::success(TileMeshes{std::move(*mesh.value), std::move(*shadow.value)});
  out.warnings = mesh.warnings;
  return out;
}

}  // namespace merian::render
