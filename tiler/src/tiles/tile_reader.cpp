// The one C++ reader of the tile contract (docs/tile-format.md): tinygltf
// (with Draco) decodes the geometry; the property table is read from the
// EXT_structural_metadata JSON and buffer views directly.
#include "merian/tile_reader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>
#include <fstream>
#include <iterator>

#include <tiny_gltf.h>

#include "merian/facade.h"
#include "merian/model.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

using json = nlohmann::json;

// Reads an accessor as uint32/float values. Buffer views that tinygltf created
// while decoding Draco are tightly packed even where tinygltf records the
// Draco attribute's own stride (it converts to the accessor's type), so for
// those the stride is the element size.
template <class Out>
bool read_accessor(const tinygltf::Model& m, int index, std::size_t original_views,
                   std::vector<Out>& out, std::string& err) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size())) {
    err = "accessor " + std::to_string(index) + " missing";
    return false;
  }
  const auto& a = m.accessors[index];
  if (a.bufferView < 0 || a.bufferView >= static_cast<int>(m.bufferViews.size())) {
    err = "accessor " + std::to_string(index) + " has no bufferView";
    return false;
  }
  const auto& v = m.bufferViews[a.bufferView];
  const auto& b = m.buffers[v.buffer];
  const int comps = tinygltf::GetNumComponentsInType(a.type);
  const int csize = tinygltf::GetComponentSizeInBytes(a.componentType);
  if (comps <= 0 || csize <= 0) {
    err = "accessor " + std::to_string(index) + " has a bad type";
    return false;
  }
  std::size_t stride = static_cast<std::size_t>(comps * csize);
  if (static_cast<std::size_t>(a.bufferView) < original_views && v.byteStride) stride = v.byteStride;
  const std::size_t start = v.byteOffset + a.byteOffset;
  if (a.count > 0 && start + stride * (a.count - 1) + comps * csize > b.data.size()) {
    err = "accessor " + std::to_string(index) + " exceeds its buffer";
    return false;
  }
  out.resize(a.count * comps);
  for (std::size_t i = 0; i < a.count; ++i) {
    const uint8_t* p = b.data.data() + start + i * stride;
    for (int k = 0; k < comps; ++k, p += csize) {
      Out& o = out[i * comps + k];
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); o = static_cast<Out>(f); break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t u; std::memcpy(&u, p, 4); o = static_cast<Out>(u); break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t u; std::memcpy(&u, p, 2); o = static_cast<Out>(u); break; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: o = static_cast<Out>(*p); break;
        case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t i; std::memcpy(&i, p, 1); o = static_cast<Out>(i); break; }
        default: err = "accessor " + std::to_string(index) + ": unsupported component type"; return false;
      }
    }
  }
  return true;
}

bool view_bytes(const tinygltf::Model& m, const json& idx, const uint8_t*& data, std::size_t& n) {
  if (!idx.is_number_integer()) return false;
  const int i = idx.get<int>();
  if (i < 0 || i >= static_cast<int>(m.bufferViews.size())) return false;
  const auto& v = m.bufferViews[i];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(m.buffers.size())) return false;
  const auto& b = m.buffers[v.buffer];
  if (v.byteOffset + v.byteLength > b.data.size()) return false;
  data = b.data.data() + v.byteOffset;
  n = v.byteLength;
  return true;
}

// The count + 1 string or array offsets of a property (`view_key`, of `type_key`,
// default UINT32) into `out`; an error message, empty on success.
std::string read_offsets(const tinygltf::Model& m, const json& p, const char* view_key, const char* type_key, std::size_t count,
                         std::vector<uint32_t>& out) {
  const std::string ot = p.value(type_key, "UINT32");
  const std::size_t os = ot == "UINT8" ? 1 : ot == "UINT16" ? 2 : ot == "UINT32" ? 4 : 0;
  if (!os) return std::string(type_key) + " " + ot + " is not UINT8, UINT16 or UINT32";
  const uint8_t* offs;
  std::size_t no;
  if (!view_bytes(m, p.contains(view_key) ? p[view_key] : json(), offs, no) || no < (count + 1) * os) return std::string("bad ") + view_key;
  out.assign(count + 1, 0);
  for (std::size_t i = 0; i <= count; ++i) std::memcpy(&out[i], offs + os * i, os);  // little-endian, as glTF
  return {};
}

// The property table as {"class", "count", "properties": {name: [...]}}.
Result<json> read_properties(const tinygltf::Model& m, const json& gltf) {
  const auto* meta = gltf.contains("extensions") ? &gltf["extensions"] : nullptr;
  if (!meta || !meta->contains("EXT_structural_metadata"))
    return Result<json>::failure("no EXT_structural_metadata");
  const json& ext = (*meta)["EXT_structural_metadata"];
  if (!ext.contains("propertyTables") || ext["propertyTables"].empty())
    return Result<json>::failure("no property table");
  const json& table = ext["propertyTables"][0];
  const std::string cls = table.value("class", "");
  const auto& classes = ext["schema"]["classes"];
  if (!classes.contains(cls)) return Result<json>::failure("class " + cls + " not in schema");
  const json& defs = classes[cls]["properties"];
  const std::size_t count = table.value("count", 0u);
  json props = json::object();
  for (const auto& [name, p] : table["properties"].items()) {
    if (!defs.contains(name)) return Result<json>::failure("property " + name + " not in schema");
    const json& def = defs[name];
    const std::string type = def.value("type", "");
    const uint8_t* data;
    std::size_t n;
    if (!view_bytes(m, p["values"], data, n)) return Result<json>::failure("property " + name + ": bad values view");
    json values = json::array();
    if (type == "STRING") {
      std::vector<uint32_t> o;
      if (std::string e = read_offsets(m, p, "stringOffsets", "stringOffsetType", count, o); !e.empty())
        return Result<json>::failure("property " + name + ": " + e);
      for (std::size_t i = 0; i < count; ++i) {
        const uint32_t a = o[i], b = o[i + 1];
        if (a > b || b > n) return Result<json>::failure("property " + name + ": string offset out of range");
        values.push_back(std::string(reinterpret_cast<const char*>(data + a), b - a));
      }
    } else if (type == "SCALAR" || type == "VEC2" || type == "VEC3" || type == "VEC4") {
      const std::string ct = def.value("componentType", "");
      const std::size_t size = ct == "FLOAT32" || ct == "INT32" || ct == "UINT32" ? 4 : ct == "INT16" || ct == "UINT16" ? 2 : 0;
      const std::size_t comps = type == "SCALAR" ? 1 : static_cast<std::size_t>(type[3] - '0');
      if (!size) return Result<json>::failure("property " + name + ": unsupported componentType " + ct);
      // Elements per row: one, or a variable-length array's share of the values by its
      // arrayOffsets (3D Metadata "Binary Table Format": count + 1 offsets counting
      // elements, ascending, the last one the number of elements).
      const bool var_array = def.value("array", false) && !def.contains("count");
      if (def.value("array", false) && !var_array) return Result<json>::failure("property " + name + ": fixed-length arrays are not read");
      std::vector<uint32_t> starts(count + 1);
      for (std::size_t i = 0; i <= count; ++i) starts[i] = static_cast<uint32_t>(i);
      if (var_array) {
        if (std::string e = read_offsets(m, p, "arrayOffsets", "arrayOffsetType", count, starts); !e.empty())
          return Result<json>::failure("property " + name + ": " + e);
        for (std::size_t i = 1; i <= count; ++i)
          if (starts[i] < starts[i - 1]) return Result<json>::failure("property " + name + ": array offsets decrease at row " + std::to_string(i));
      }
      if (n < starts[count] * comps * size) return Result<json>::failure("property " + name + ": values shorter than its elements");
      auto component = [&](std::size_t k) -> json {
        const uint8_t* q = data + k * size;
        if (ct == "FLOAT32") { float f; std::memcpy(&f, q, 4); return f; }
        if (ct == "INT32") { int32_t v; std::memcpy(&v, q, 4); return v; }
        if (ct == "UINT32") { uint32_t v; std::memcpy(&v, q, 4); return v; }
        if (ct == "INT16") { int16_t v; std::memcpy(&v, q, 2); return v; }
        uint16_t v;
        std::memcpy(&v, q, 2);
        return v;
      };
      auto element = [&](std::size_t e) -> json {
        if (comps == 1) return component(e);
        json v = json::array();
        for (std::size_t c = 0; c < comps; ++c) v.push_back(component(e * comps + c));
        return v;
      };
      for (std::size_t i = 0; i < count; ++i) {
        if (!var_array) {
          values.push_back(element(i));
          continue;
        }
        json row = json::array();
        for (uint32_t e = starts[i]; e < starts[i + 1]; ++e) row.push_back(element(e));
        values.push_back(std::move(row));
      }
    } else {
      return Result<json>::failure("property " + name + ": unsupported type " + type);
    }
    props[name] = std::move(values);
  }
  // A property left out of the table reads as its class default for every row
  // (EXT_structural_metadata: optional properties may be omitted).
  for (const auto& [name, def] : defs.items())
    if (!props.contains(name) && def.contains("default")) props[name] = json::array_t(count, def["default"]);
  return Result<json>::success({{"class", cls}, {"count", count}, {"properties", props}});
}

// MERIAN_npr_edges (docs/tile-format.md): the records derived from the decoded
// primitive, its outline and the rows' source ids (seeds), as derive_edge_records
// does. Returns an error message, empty on success. Needs the geometry read.
std::string derive_npr_edges(const tinygltf::Value& ext, const json& properties, DecodedPrimitive& out) {
  if (!ext.Has("version") || ext.Get("version").GetNumberAsInt() != 2)
    return "version 2 expected (the records are derived from the primitive)";
  const std::size_t nv = out.positions.size() / 3;
  if (out.normals.size() != 3 * nv || out.feature_ids.size() != nv) return "the primitive needs NORMAL and _FEATURE_ID_0";
  TileContent c;
  c.mesh.positions = out.positions, c.mesh.normals = out.normals;
  c.mesh.feature_ids = out.feature_ids, c.mesh.indices = out.indices;
  c.edges.lines = out.outline;
  const json ids = properties.value("properties", json::object()).value("source_id", json::array());
  for (const auto& id : ids) c.features.push_back({}), c.features.back().source_id = id.is_string() ? id.get<std::string>() : "";
  const EdgeRecords r = derive_edge_records(c);
  out.edge_lines = out.outline;
  out.edge_lines.insert(out.edge_lines.end(), r.smooth.lines.begin(), r.smooth.lines.end());
  const std::size_t n = r.info.size();
  out.edge_normals.resize(6 * n);
  for (std::size_t i = 0; i < n; ++i) {
    std::copy_n(&r.normal_a[3 * i], 3, &out.edge_normals[6 * i]);
    std::copy_n(&r.normal_b[3 * i], 3, &out.edge_normals[6 * i + 3]);
  }
  out.edge_info = r.info;
  return {};
}

// Façade parameters (docs/tile-format.md "Façades"): derived from the decoded
// primitive, the rows' levels and source ids, as merian/facade.h says.
void derive_facade(const json& properties, DecodedPrimitive& out) {
  const std::size_t nv = out.positions.size() / 3;
  if (out.normals.size() != 3 * nv || out.feature_ids.size() != nv || nv == 0) return;
  const json props = properties.value("properties", json::object());
  FacadeInput in;
  in.positions = &out.positions, in.normals = &out.normals, in.feature_ids = &out.feature_ids;
  in.surfaces = &out.surfaces, in.indices = &out.indices;
  for (const auto& l : props.value("levels", json::array())) in.levels.push_back(l.is_number() ? l.get<int>() : -1);
  for (const auto& id : props.value("source_id", json::array())) in.source_ids.push_back(id.is_string() ? id.get<std::string>() : "");
  for (const auto& e : props.value("entrances", json::array())) in.doors.push_back(entrance_metres(e));
  Facades f = derive_facades(in);
  out.facade = std::move(f.vertex);
  out.facade_features = std::move(f.features);
}

// The attribute of the EXT_mesh_features feature id set labelled "surface"
// ("_FEATURE_ID_<n>"), empty if there is none; error set if it is malformed.
std::string surface_attribute(const json& prim, int& count, std::string& err) {
  const json* ext = prim.contains("extensions") ? &prim["extensions"] : nullptr;
  if (!ext || !ext->contains("EXT_mesh_features")) return {};
  const json& sets = (*ext)["EXT_mesh_features"].value("featureIds", json::array());
  for (const auto& set : sets) {
    if (set.value("label", "") != "surface") continue;
    // building tiles count 3 surfaces, ground tiles every class (docs/tile-format.md "Surface tags")
    count = set.value("featureCount", 0);
    if (!set.contains("attribute") || !set["attribute"].is_number_integer() || (count != 3 && count != kSurfaceCount)) {
      err = "the \"surface\" feature id set needs an attribute and featureCount 3 or " + std::to_string(kSurfaceCount);
      return {};
    }
    return "_FEATURE_ID_" + std::to_string(set["attribute"].get<int>());
  }
  return {};
}

// The shadow volume of a decoded primitive, as the tiler derived it before
// encoding (merian/shadow_volume.h): Draco keeps equal positions equal and
// normals within its quantisation, so the casters and quads are the same.
DecodedPrimitive derive_shadow_volume(const DecodedPrimitive& p) {
  Mesh m, sv;
  m.positions = p.positions, m.normals = p.normals, m.feature_ids = p.feature_ids, m.indices = p.indices;
  derive_shadow_volumes(m, {}, sv);
  DecodedPrimitive out;
  out.positions = std::move(sv.positions), out.normals = std::move(sv.normals);
  out.feature_ids = std::move(sv.feature_ids), out.indices = std::move(sv.indices);
  return out;
}


// EXT_mesh_gpu_instancing (docs/tile-format.md "Trees"): the primitive drawn
// once per instance of every node that instances mesh `mi`, each copy moved
// by T · R · S (positions) and R · S⁻¹ (normals, renormalised) and carrying
// the instance's feature id (EXT_instance_features _FEATURE_ID_0); the outline
// repeated per copy. A primitive no instancing node draws is returned as is.
// Error message, empty on success.
std::string expand_instances(const tinygltf::Model& model, std::size_t original_views, int mi, DecodedPrimitive& p) {
  DecodedPrimitive out;
  bool instanced = false;
  std::string e;
  for (const auto& node : model.nodes) {
    if (node.mesh != mi) continue;
    auto ext = node.extensions.find("EXT_mesh_gpu_instancing");
    if (ext == node.extensions.end()) continue;
    instanced = true;
    const tinygltf::Value& attrs = ext->second.Get("attributes");
    auto attr = [&](const char* name, std::vector<float>& v, std::size_t comps) {
      if (!attrs.Has(name)) return std::string(name) + " missing";
      if (!read_accessor(model, attrs.Get(name).GetNumberAsInt(), original_views, v, e)) return std::string(name) + ": " + e;
      if (v.size() % comps) return std::string(name) + ": not " + std::to_string(comps) + " components";
      return std::string();
    };
    std::vector<float> t, r, s, f;
    for (auto [name, v, comps] : {std::tuple{"TRANSLATION", &t, 3}, std::tuple{"ROTATION", &r, 4}, std::tuple{"SCALE", &s, 3},
                                  std::tuple{"_FEATURE_ID_0", &f, 1}})
      if (auto err = attr(name, *v, comps); !err.empty()) return "EXT_mesh_gpu_instancing " + err;
    const std::size_t n = f.size();
    if (t.size() != 3 * n || r.size() != 4 * n || s.size() != 3 * n) return "EXT_mesh_gpu_instancing: attributes of different counts";
    const std::size_t nv = p.positions.size() / 3;
    for (std::size_t i = 0; i < n; ++i) {
      const auto base = static_cast<uint32_t>(out.positions.size() / 3);
      const double qx = r[4 * i], qy = r[4 * i + 1], qz = r[4 * i + 2], qw = r[4 * i + 3];
      // rotation matrix of the unit quaternion (rows)
      const double R[9] = {1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw),
                           2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw),
                           2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)};
      const float* S = &s[3 * i];
      const float* T = &t[3 * i];
      for (std::size_t v = 0; v < nv; ++v) {
        // in doubles, in the order instancing.js computes them: both readers give the same floats
        const double a[3] = {double(p.positions[3 * v]) * S[0], double(p.positions[3 * v + 1]) * S[1], double(p.positions[3 * v + 2]) * S[2]};
        const double b[3] = {double(p.normals[3 * v]) / S[0], double(p.normals[3 * v + 1]) / S[1], double(p.normals[3 * v + 2]) / S[2]};
        double nb[3], len = 0;
        for (int k = 0; k < 3; ++k) {
          out.positions.push_back(float(R[3 * k] * a[0] + R[3 * k + 1] * a[1] + R[3 * k + 2] * a[2] + T[k]));
          nb[k] = R[3 * k] * b[0] + R[3 * k + 1] * b[1] + R[3 * k + 2] * b[2];
          len += nb[k] * nb[k];
        }
        len = len > 0 ? std::sqrt(len) : 1;
        for (double c : nb) out.normals.push_back(float(c / len));
        out.feature_ids.push_back(static_cast<uint32_t>(f[i] + 0.5f));
      }
      out.surfaces.insert(out.surfaces.end(), p.surfaces.begin(), p.surfaces.end());
      for (uint32_t k : p.indices) out.indices.push_back(base + k);
      for (uint32_t k : p.outline) out.outline.push_back(base + k);
    }
  }
  if (instanced) p = std::move(out);
  return {};
}

}  // namespace

Result<DecodedTile> read_glb_bytes(const std::vector<uint8_t>& bytes) {
  using R = Result<DecodedTile>;
  // JSON chunk as written (GLB: 12-byte header, then chunk length + type).
  if (bytes.size() < 20) return R::failure("not a glb: too short");
  uint32_t magic, json_len, json_type;
  std::memcpy(&magic, bytes.data(), 4);
  std::memcpy(&json_len, bytes.data() + 12, 4);
  std::memcpy(&json_type, bytes.data() + 16, 4);
  if (magic != 0x46546C67 || json_type != 0x4E4F534A || 20ull + json_len > bytes.size())
    return R::failure("not a glb: bad header");
  DecodedTile tile;
  tile.gltf = json::parse(bytes.begin() + 20, bytes.begin() + 20 + json_len, nullptr, false);
  if (tile.gltf.is_discarded()) return R::failure("glb JSON chunk does not parse");

  const std::size_t original_views = tile.gltf.contains("bufferViews") ? tile.gltf["bufferViews"].size() : 0;
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  if (!loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size())))
    return R::failure("tinygltf: " + err);
  // the property table first: the edge records' seeds need the source ids
  auto props = read_properties(model, tile.gltf);
  if (!props.ok()) return R::failure(props.errors.front());
  tile.properties = std::move(*props.value);
  DecodedPrimitive casters;  // the primitives with MERIAN_shadow_volume, merged
  std::size_t shadow_primitives = 0;
  for (std::size_t mi = 0; mi < model.meshes.size(); ++mi) {
    for (std::size_t pi = 0; pi < model.meshes[mi].primitives.size(); ++pi) {
      const auto& prim = model.meshes[mi].primitives[pi];
      DecodedPrimitive out;
      std::string e;
      auto attr = [&](const char* name) {
        auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
      };
      if (!read_accessor(model, attr("POSITION"), original_views, out.positions, e) ||
          !read_accessor(model, attr("NORMAL"), original_views, out.normals, e) ||
          !read_accessor(model, prim.indices, original_views, out.indices, e))
        return R::failure("primitive: " + e);
      if (attr("_FEATURE_ID_0") >= 0) {
        std::vector<float> f;
        if (!read_accessor(model, attr("_FEATURE_ID_0"), original_views, f, e)) return R::failure("primitive: " + e);
        out.feature_ids.reserve(f.size());
        for (float v : f) out.feature_ids.push_back(static_cast<uint32_t>(v + 0.5f));
      }
      int surface_count = 0;
      if (const std::string sa = surface_attribute(tile.gltf["meshes"][mi]["primitives"][pi], surface_count, e); !e.empty()) {
        return R::failure("EXT_mesh_features: " + e);
      } else if (!sa.empty()) {
        std::vector<float> f;
        if (!read_accessor(model, attr(sa.c_str()), original_views, f, e)) return R::failure("surfaces: " + e);
        out.surfaces.reserve(f.size());
        for (float v : f) {
          if (!(v >= 0 && v < surface_count && v == static_cast<int>(v)))
            return R::failure(sa + " (surface) value " + std::to_string(v) + " is not below its featureCount " + std::to_string(surface_count));
          out.surfaces.push_back(static_cast<uint8_t>(v));
        }
      }
      auto ext = prim.extensions.find("CESIUM_primitive_outline");
      if (ext != prim.extensions.end() && ext->second.Has("indices")) {
        if (!read_accessor(model, ext->second.Get("indices").GetNumberAsInt(), original_views, out.outline, e))
          return R::failure("outline: " + e);
      }
      {
        const std::size_t nv = out.positions.size() / 3;
        if (out.normals.size() != 3 * nv || (!out.surfaces.empty() && out.surfaces.size() != nv))
          return R::failure("primitive: NORMAL and surfaces not one per vertex");
      }
      if (auto r = expand_instances(model, original_views, static_cast<int>(mi), out); !r.empty()) return R::failure(r);
      const std::size_t nv = out.positions.size() / 3;
      if (!out.surfaces.empty() && out.surfaces.size() != nv) return R::failure("surfaces: not one per vertex");
      for (uint32_t i : out.indices)
        if (i >= nv) return R::failure("triangle index out of range");
      for (uint32_t i : out.outline)
        if (i >= nv) return R::failure("outline index out of range");
      if (auto npr = prim.extensions.find("MERIAN_npr_edges"); npr != prim.extensions.end()) {
        if (auto r = derive_npr_edges(npr->second, tile.properties, out); !r.empty()) return R::failure("MERIAN_npr_edges: " + r);
      }
      // façades are the buildings' walls; an instanced prototype (a tree's trunk) has none
      const bool instanced = std::any_of(model.nodes.begin(), model.nodes.end(), [&](const tinygltf::Node& n) {
        return n.mesh == static_cast<int>(mi) && n.extensions.count("EXT_mesh_gpu_instancing");
      });
      if (!instanced) derive_facade(tile.properties, out);
      if (auto sv = prim.extensions.find("MERIAN_shadow_volume"); sv != prim.extensions.end()) {
        // docs/tile-format.md "Shadow volumes": derived from this primitive as decoded
        if (!sv->second.Has("version") || sv->second.Get("version").GetNumberAsInt() != 2)
          return R::failure("MERIAN_shadow_volume: version 2 expected (the volume is derived from the primitive)");
        if (out.feature_ids.size() != nv || out.normals.size() != 3 * nv)
          return R::failure("MERIAN_shadow_volume: the primitive needs NORMAL and _FEATURE_ID_0");
        // one volume per tile, derived once: a tree tile's prototypes (one primitive each)
        // cast together, as the client derives it from their merged instances
        const auto base = static_cast<uint32_t>(casters.positions.size() / 3);
        casters.positions.insert(casters.positions.end(), out.positions.begin(), out.positions.end());
        casters.normals.insert(casters.normals.end(), out.normals.begin(), out.normals.end());
        casters.feature_ids.insert(casters.feature_ids.end(), out.feature_ids.begin(), out.feature_ids.end());
        for (uint32_t i : out.indices) casters.indices.push_back(base + i);
        ++shadow_primitives;
      }
      tile.primitives.push_back(std::move(out));
    }
  }
  if (shadow_primitives > 1 && tile.gltf.value("nodes", json::array()).size() != shadow_primitives)
    return R::failure("MERIAN_shadow_volume: on more than one primitive of a tile without instancing");
  if (shadow_primitives) tile.shadow_volume = derive_shadow_volume(casters);
  return R::success(std::move(tile));
}

Result<DecodedTile> read_glb_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<DecodedTile>::failure("cannot open " + path);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto r = read_glb_bytes(bytes);
  if (!r.ok()) r.errors.front() = path + ": " + r.errors.front();
  return r;
}

}  // namespace merian
