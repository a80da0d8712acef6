// A tile's .glb decoded (merian_tiles_io) into the runner's MeshData.
#include "tile_mesh.h"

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

// "#rrggbb" → true and the bytes.
bool hex_colour(const nlohmann::json& v, uint8_t rgb[3]) {
  if (!v.is_string()) return false;
  const std::string& s = v.get_ref<const std::string&>();
  if (s.size() != 7 || s[0] != '#') return false;
  for (int k = 0; k < 3; ++k) {
    unsigned x = 0;
    for (int j = 1 + 2 * k; j < 3 + 2 * k; ++j) {
      const char c = s[size_t(j)];
      const int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
      if (d < 0) return false;
      x = x * 16 + unsigned(d);
    }
    rgb[k] = uint8_t(x);
  }
  return true;
}

}  // namespace

void append_roof_colours(size_t vertices, const std::vector<uint8_t>& surfaces, const std::vector<uint32_t>& feature_ids,
                         const nlohmann::json& roof_colour, std::vector<uint8_t>& out) {
  const size_t n = vertices, at = out.size();
  out.resize(at + 4 * n, 0);
  if (surfaces.size() != n || feature_ids.size() != n || !roof_colour.is_array()) return;
  for (size_t i = 0; i < n; ++i) {
    uint8_t rgb[3];
    if (surfaces[i] != 2 || feature_ids[i] >= roof_colour.size() || !hex_colour(roof_colour[feature_ids[i]], rgb)) continue;
    std::copy(rgb, rgb + 3, &out[at + 4 * i]);
    out[at + 4 * i + 3] = 255;
  }
}

namespace {

// Primitives merged into one mesh; with `colours` (the property table's
// roof_colour array) the roof colour attribute too.
Result<MeshData> merge(const std::string& path, const std::vector<DecodedPrimitive>& prims, const nlohmann::json* colours) {
  MeshData m;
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
    if (colours) append_roof_colours(n, p.surfaces, p.feature_ids, *colours, m.roof_colours);
  }
  return Result<MeshData>::success(std::move(m));
}

}  // namespace

Result<TileMeshes> load_tile_meshes(const std::string& path) {
  auto tile = read_glb_file(path);
  if (!tile.ok()) {
    Result<TileMeshes> r;
    r.errors = tile.errors;
    if (r.errors.empty()) r.errors.push_back(path + ": cannot decode");
    return r;
  }
  const nlohmann::json none;
  const auto& props = tile.value->properties;
  const nlohmann::json& colours = props.is_object() && props.contains("properties") && props["properties"].contains("roof_colour")
                                      ? props["properties"]["roof_colour"] : none;
  auto mesh = merge(path, tile.value->primitives, &colours);
  if (!mesh.ok()) return Result<TileMeshes>::failure(mesh.errors[0]);
  auto shadow = merge(path, {tile.value->shadow_volume}, nullptr);
  if (!shadow.ok()) return Result<TileMeshes>::failure(shadow.errors[0]);
  return Result<TileMeshes>::success(TileMeshes{std::move(*mesh.value), std::move(*shadow.value)});
}

}  // namespace merian::render
