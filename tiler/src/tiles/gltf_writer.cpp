// One tile → one .glb (docs/tile-format.md ".glb content").
// Geometry is Draco-compressed (KHR_draco_mesh_compression) with draco::Encoder
// directly. Draco's edgebreaker reorders (and may split) vertices, so after
// encoding we decode the buffer again and remap the CESIUM_primitive_outline
// indices onto the decoded vertices: a vertex is matched by (feature id,
// quantised position) and, among those, the closest normal; identical tuples
// are interchangeable, and every remapped pair is checked to be an edge of a
// decoded triangle (CESIUM_primitive_outline requires triangle edges).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include <draco/attributes/attribute_quantization_transform.h>
#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include "gltf_enums.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

using json = nlohmann::json;

int draco_attribute(draco::Mesh& dm, draco::GeometryAttribute::Type type, int comps,
                    draco::DataType dt, std::size_t n, const void* data) {
  draco::GeometryAttribute ga;
  const int size = static_cast<int>(draco::DataTypeLength(dt)) * comps;
  ga.Init(type, nullptr, static_cast<int8_t>(comps), dt, false, size, 0);
  const int id = dm.AddAttribute(ga, false, static_cast<uint32_t>(n));
  auto* att = dm.attribute(id);
  const auto* bytes = static_cast<const uint8_t*>(data);
  for (std::size_t i = 0; i < n; ++i)
    att->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)), bytes + i * size);
  return id;
}

// Distinct xyz triples (by bit pattern, in sorted order) and, per vertex,
// the index of its triple.
std::vector<float> unique_values(const std::vector<float>& xyz, std::size_t n, std::vector<uint32_t>& index_of) {
  struct Key {
    uint32_t b[3];
    uint32_t v;
  };
  std::vector<Key> keys(n);
  for (uint32_t i = 0; i < n; ++i) {
    std::memcpy(keys[i].b, &xyz[3 * i], 12);
    keys[i].v = i;
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return std::lexicographical_compare(a.b, a.b + 3, b.b, b.b + 3);
  });
  std::vector<float> out;
  index_of.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (k == 0 || !std::equal(keys[k].b, keys[k].b + 3, keys[k - 1].b)) out.insert(out.end(), &xyz[3 * keys[k].v], &xyz[3 * keys[k].v] + 3);
    index_of[keys[k].v] = static_cast<uint32_t>(out.size() / 3 - 1);
  }
  return out;
}

struct Decoded {
  std::vector<float> pos, nrm;
  std::vector<uint32_t> fid, tri;
};

Decoded decode_points(const draco::Mesh& m, int pos_id, int nrm_id, int fid_id) {
  Decoded d;
  const auto n = m.num_points();
  d.pos.resize(3 * n);
  d.nrm.resize(3 * n);
  d.fid.resize(n);
  const auto* pa = m.GetAttributeByUniqueId(pos_id);
  const auto* na = m.GetAttributeByUniqueId(nrm_id);
  const auto* fa = m.GetAttributeByUniqueId(fid_id);
  for (draco::PointIndex p(0); p < n; ++p) {
    pa->ConvertValue<float>(pa->mapped_index(p), 3, &d.pos[3 * p.value()]);
    na->ConvertValue<float>(na->mapped_index(p), 3, &d.nrm[3 * p.value()]);
    fa->ConvertValue<uint32_t>(fa->mapped_index(p), 1, &d.fid[p.value()]);
  }
  d.tri.reserve(3 * m.num_faces());
  for (draco::FaceIndex f(0); f < m.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) d.tri.push_back(m.face(f)[k].value());
  return d;
}

// Draco's own quantiser (AttributeQuantizationTransform + Quantizer): the same
// grid for the original and the decoded positions, so keys match exactly.
struct Grid {
  float min[3];
  float inv_delta;
  uint64_t key(const float* p, uint32_t fid) const {
    uint64_t k = fid;
    for (int i = 0; i < 3; ++i) {
      const auto q = static_cast<int64_t>(std::floor((p[i] - min[i]) * inv_delta + 0.5f));
      k = k * 1000003ull ^ static_cast<uint64_t>(q + (1ll << 21));
      k ^= k >> 29;
    }
    return k;
  }
};

// Remaps original line pairs onto decoded vertices. Returns the number of
// pairs that could not be matched to a decoded triangle edge.
std::size_t remap_outline(const Mesh& mesh, const EdgeSet& edges, const Decoded& d,
                          const Grid& grid, std::vector<uint32_t>& out) {
  // Decoded points by key: open-addressing hash (linear probing) whose slots
  // start chains through `next`; triangles by point as a CSR adjacency. Both
  // O(n) to build, no sorting.
  const uint32_t np = static_cast<uint32_t>(d.fid.size());
  std::size_t cap = 16;
  while (cap < 2 * static_cast<std::size_t>(np)) cap <<= 1;
  std::vector<uint64_t> slot_key(cap);
  std::vector<uint32_t> slot_head(cap, UINT32_MAX), next(np, UINT32_MAX);
  auto find_slot = [&](uint64_t key) {
    std::size_t h = (key * 0x9E3779B97F4A7C15ull) >> 20 & (cap - 1);
    while (slot_head[h] != UINT32_MAX && slot_key[h] != key) h = (h + 1) & (cap - 1);
    return h;
  };
  for (uint32_t p = 0; p < np; ++p) {
    const uint64_t key = grid.key(&d.pos[3 * p], d.fid[p]);
    const std::size_t h = find_slot(key);
    slot_key[h] = key;
    next[p] = slot_head[h];
    slot_head[h] = p;
  }
  std::vector<uint32_t> tri_start(np + 1, 0), tri_of(d.tri.size());
  for (uint32_t v : d.tri) ++tri_start[v + 1];
  for (uint32_t p = 0; p < np; ++p) tri_start[p + 1] += tri_start[p];
  {
    std::vector<uint32_t> fill(tri_start.begin(), tri_start.end() - 1);
    for (uint32_t c = 0; c < d.tri.size(); ++c) tri_of[fill[d.tri[c]]++] = c / 3;
  }
  auto is_edge = [&](uint32_t a, uint32_t b) {
    for (uint32_t k = tri_start[a]; k < tri_start[a + 1]; ++k) {
      const uint32_t* t = &d.tri[3 * tri_of[k]];
      if (t[0] == b || t[1] == b || t[2] == b) return true;
    }
    return false;
  };

  // Candidates for an original vertex, best normal first; ties (identical
  // tuples, e.g. vertices Draco split) are all kept.
  auto candidates = [&](uint32_t v, std::vector<std::pair<float, uint32_t>>& c) {
    c.clear();
    const float* n = &mesh.normals[3 * v];
    const uint64_t key = grid.key(&mesh.positions[3 * v], mesh.feature_ids[v]);
    const std::size_t h = find_slot(key);
    for (uint32_t p = slot_head[h]; p != UINT32_MAX; p = next[p]) {
      if (d.fid[p] != mesh.feature_ids[v]) continue;  // key collision
      const float dot = n[0] * d.nrm[3 * p] + n[1] * d.nrm[3 * p + 1] + n[2] * d.nrm[3 * p + 2];
      c.emplace_back(-dot, p);
    }
    if (c.size() > 1) std::sort(c.begin(), c.end());
  };
  std::vector<std::pair<float, uint32_t>> ca, cb;
  std::size_t failed = 0;
  out.clear();
  out.reserve(edges.lines.size());
  for (std::size_t i = 0; i + 1 < edges.lines.size(); i += 2) {
    candidates(edges.lines[i], ca);
    candidates(edges.lines[i + 1], cb);
    bool found = false;
    for (const auto& [da, pa] : ca) {
      for (const auto& [db, pb] : cb) {
        if (is_edge(pa, pb)) {
          out.push_back(pa);
          out.push_back(pb);
          found = true;
          break;
        }
      }
      if (found) break;
    }
    if (!found) ++failed;
  }
  return failed;
}

void align(std::vector<uint8_t>& bin, std::size_t a) {
  while (bin.size() % a) bin.push_back(0);
}

// Appends raw bytes as a new bufferView (8-byte aligned, as
// EXT_structural_metadata requires) and returns its index.
int add_view(json& views, std::vector<uint8_t>& bin, const void* data, std::size_t n) {
  align(bin, 8);
  json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", n}};
  const auto* b = static_cast<const uint8_t*>(data);
  bin.insert(bin.end(), b, b + n);
  views.push_back(v);
  return static_cast<int>(views.size() - 1);
}

// String or array offsets (ascending, from 0) as a new view in the smallest type that
// holds the last one (3D Metadata stringOffsetType / arrayOffsetType); its index, and
// the type's name in `type`.
int offsets_view(json& views, std::vector<uint8_t>& bin, const std::vector<uint32_t>& offsets, const char*& type) {
  if (offsets.back() <= 0xFF) {
    const std::vector<uint8_t> o(offsets.begin(), offsets.end());
    type = "UINT8";
    return add_view(views, bin, o.data(), o.size());
  }
  if (offsets.back() <= 0xFFFF) {
    const std::vector<uint16_t> o(offsets.begin(), offsets.end());
    type = "UINT16";
    return add_view(views, bin, o.data(), o.size() * 2);
  }
  type = "UINT32";
  return add_view(views, bin, offsets.data(), offsets.size() * 4);
}

// A STRING column (values exactly as long as the last offset, 3D Metadata
// "Binary Table Format"), or null when every string is empty: a bufferView may
// not be empty (glTF 2.0: byteLength >= 1), so such a column is left out of the
// table and readers take the class default "" (EXT_structural_metadata: an
// optional property may be omitted).
json string_property(json& views, std::vector<uint8_t>& bin,
                     const std::vector<FeatureRow>& rows, std::string FeatureRow::*field) {
  std::string chars;
  std::vector<uint32_t> offsets{0};
  for (const auto& r : rows) {
    chars += r.*field;
    offsets.push_back(static_cast<uint32_t>(chars.size()));
  }
  if (chars.empty()) return nullptr;
  const int values = add_view(views, bin, chars.data(), chars.size());
  // most columns of a tile are under 64 KiB, many under 256 B
  const char* type;
  const int offs = offsets_view(views, bin, offsets, type);
  return {{"values", values}, {"stringOffsets", offs}, {"stringOffsetType", type}};
}

// The entrances column: a variable-length array of VEC2 INT16 per row (x, z in
// decimetres; 3D Metadata "Binary Table Format"): the values, then count + 1
// arrayOffsets counting elements (VEC2s, not bytes), in the smallest arrayOffsetType
// that holds the last one. Null when every row is empty: the column is left out and
// readers take the class default [] (as string_property).
json vec2_array_property(json& views, std::vector<uint8_t>& bin, const std::vector<FeatureRow>& rows,
                         std::vector<int16_t> FeatureRow::*field) {
  std::vector<int16_t> values;
  std::vector<uint32_t> offsets{0};
  for (const auto& r : rows) {
    values.insert(values.end(), (r.*field).begin(), (r.*field).end());
    offsets.push_back(static_cast<uint32_t>(values.size() / 2));
  }
  if (values.empty()) return nullptr;
  const int v = add_view(views, bin, values.data(), values.size() * 2);
  const char* type;
  const int offs = offsets_view(views, bin, offsets, type);
  return {{"values", v}, {"arrayOffsets", offs}, {"arrayOffsetType", type}};
}

template <class T, class F>
json scalar_property(json& views, std::vector<uint8_t>& bin, const std::vector<FeatureRow>& rows, F get) {
  std::vector<T> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(get(r));
  return {{"values", add_view(views, bin, v.data(), v.size() * sizeof(T))}};
}

// Generalized tiles (any row standing for members) carry three more columns.
bool generalized(const std::vector<FeatureRow>& rows) {
  return std::any_of(rows.begin(), rows.end(), [](const FeatureRow& r) { return r.member_count > 0; });
}

// Every row has a source id, a height and a min_height (required). The other
// properties are optional with a noData and a default, so that every client
// reads a missing value alike: "" for strings (also for a column left out),
// -1 for unknown levels, [] for the entrances (no doors).
json schema(bool with_members, bool with_entrances) {
  auto required_str = json{{"type", "STRING"}, {"required", true}};
  auto str = json{{"type", "STRING"}, {"noData", ""}, {"default", ""}};
  auto f32 = json{{"type", "SCALAR"}, {"componentType", "FLOAT32"}, {"required", true}};
  json j = {{"id", "merian"},
          {"classes",
           {{"building",
             {{"properties",
               {{"source_id", required_str},
                {"name", str},
                {"height", f32},
                {"min_height", f32},
                {"levels", {{"type", "SCALAR"}, {"componentType", "INT16"}, {"noData", -1}, {"default", -1}}},
                {"building", str},
                {"roof_shape", str},
                {"roof_colour", str},
                {"fallbacks", str}}}}}}}};
  // only in tiles with a door: the schema of every other tile stays as it was
  if (with_entrances)
    j["classes"]["building"]["properties"]["entrances"] = {
        {"type", "VEC2"}, {"componentType", "INT16"}, {"array", true}, {"noData", json::array()}, {"default", json::array()}};
  if (with_members) {
    auto& props = j["classes"]["building"]["properties"];
    props["members"] = str;
    props["member_count"] = {{"type", "SCALAR"}, {"componentType", "UINT32"}, {"required", true}};
    props["landmark"] = str;
  }
  return j;
}

// One triangle primitive of `c` (Draco geometry, the outline remapped onto the
// decoded vertices, MERIAN_npr_edges and MERIAN_shadow_volume markers), its
// bufferViews, bytes and accessors appended; `table_set`: the feature id set
// over the property table (instanced prototypes take their ids per instance).
Result<json> encode_primitive(const TileContent& c, const EncodeOptions& opt, bool table_set, json& views, std::vector<uint8_t>& bin,
                              json& accessors) {
  const Mesh& m = c.mesh;
  const std::size_t nv = m.vertex_count();
  if (nv == 0 || m.indices.empty()) return Result<json>::failure("tile has no triangles");
  if (c.features.size() > 65535) return Result<json>::failure("more than 65535 features in a tile");
  for (const FeatureRow& r : c.features)
    if (r.entrances.size() % 2) return Result<json>::failure(r.source_id + ": entrances are not x, z pairs");
  // Surface tags (_FEATURE_ID_1: 0 ground, 1 wall, 2 roof, 3.. ground classes) when the model gave them.
  const bool has_surfaces = m.surfaces.size() == nv;
  bool ground_classes = false;
  if (has_surfaces)
    for (uint8_t s : m.surfaces) {
      if (s >= kSurfaceCount)
        return Result<json>::failure("surface tag " + std::to_string(s) + " is not below " + std::to_string(kSurfaceCount));
      ground_classes = ground_classes || s > static_cast<uint8_t>(Surface::roof);
    }
  // building tiles keep the three building surfaces; ground tiles count every class
  const int surface_count = ground_classes ? kSurfaceCount : 3;

  // --- Draco mesh. Attribute values are deduplicated here (sorting bit
  // patterns is cheaper than Draco's hashing): positions shared by walls and
  // caps become one value, so edgebreaker sees the connectivity; points are
  // unique (position, normal, feature id, surface) tuples.
  draco::Mesh dm;
  std::vector<uint32_t> pos_of, nrm_of;
  const std::vector<float> pos_values = unique_values(m.positions, nv, pos_of);
  const std::vector<float> nrm_values = unique_values(m.normals, nv, nrm_of);
  std::vector<uint32_t> point_of(nv);
  std::vector<std::array<uint32_t, 4>> points;
  {
    std::vector<uint32_t> order(nv);
    for (uint32_t i = 0; i < nv; ++i) order[i] = i;
    auto tuple = [&](uint32_t i) {
      return std::array<uint32_t, 4>{pos_of[i], nrm_of[i], m.feature_ids[i], has_surfaces ? m.surfaces[i] : 0u};
    };
    std::sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) { return tuple(x) < tuple(y); });
    for (std::size_t k = 0; k < nv; ++k) {
      if (k == 0 || tuple(order[k]) != points.back()) points.push_back(tuple(order[k]));
      point_of[order[k]] = static_cast<uint32_t>(points.size() - 1);
    }
  }
  dm.set_num_points(static_cast<uint32_t>(points.size()));
  const int pos_id = draco_attribute(dm, draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32, pos_values.size() / 3, pos_values.data());
  const int nrm_id = draco_attribute(dm, draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32, nrm_values.size() / 3, nrm_values.data());
  std::vector<uint16_t> fid16(c.features.size());
  for (std::size_t i = 0; i < fid16.size(); ++i) fid16[i] = static_cast<uint16_t>(i);
  const int fid_id = draco_attribute(dm, draco::GeometryAttribute::GENERIC, 1, draco::DT_UINT16, fid16.size(), fid16.data());
  // Surfaces: a second generic integer attribute (UINT8, lossless, entropy coded), values 0..surface_count-1.
  uint8_t surface_values[kSurfaceCount];
  for (int k = 0; k < kSurfaceCount; ++k) surface_values[k] = static_cast<uint8_t>(k);
  const int srf_id = has_surfaces ? draco_attribute(dm, draco::GeometryAttribute::GENERIC, 1, draco::DT_UINT8, surface_count, surface_values) : -1;
  for (int id : {pos_id, nrm_id, fid_id, srf_id})
    if (id >= 0) dm.attribute(id)->SetExplicitMapping(points.size());
  for (uint32_t p = 0; p < points.size(); ++p) {
    dm.attribute(pos_id)->SetPointMapEntry(draco::PointIndex(p), draco::AttributeValueIndex(points[p][0]));
    dm.attribute(nrm_id)->SetPointMapEntry(draco::PointIndex(p), draco::AttributeValueIndex(points[p][1]));
    dm.attribute(fid_id)->SetPointMapEntry(draco::PointIndex(p), draco::AttributeValueIndex(points[p][2]));
    if (srf_id >= 0) dm.attribute(srf_id)->SetPointMapEntry(draco::PointIndex(p), draco::AttributeValueIndex(points[p][3]));
  }
  dm.SetNumFaces(m.indices.size() / 3);
  for (std::size_t t = 0; t < m.indices.size() / 3; ++t)
    dm.SetFace(draco::FaceIndex(static_cast<uint32_t>(t)),
               {draco::PointIndex(point_of[m.indices[3 * t]]), draco::PointIndex(point_of[m.indices[3 * t + 1]]),
                draco::PointIndex(point_of[m.indices[3 * t + 2]])});

  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (std::size_t i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], m.positions[3 * i + k]);
      hi[k] = std::max(hi[k], m.positions[3 * i + k]);
    }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const int bits = opt.position_bits > 0 ? opt.position_bits : position_bits_for(extent, opt.position_error);

  // Surface tags use Draco's default for integer attributes at this speed (measured: as
  // small as difference prediction, 35 % smaller than none).
  draco::Encoder enc;
  enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
  enc.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, opt.normal_bits);
  enc.SetSpeedOptions(opt.speed, opt.speed);
  enc.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  draco::EncoderBuffer eb;
  if (auto st = enc.EncodeMeshToBuffer(dm, &eb); !st.ok())
    return Result<json>::failure(std::string("draco encode: ") + st.error_msg());

  // --- decode what we wrote, remap the outline onto the decoded vertices.
  draco::DecoderBuffer db;
  db.Init(eb.data(), eb.size());
  draco::Decoder dec;
  auto decoded = dec.DecodeMeshFromBuffer(&db);
  if (!decoded.ok()) return Result<json>::failure("draco decode of own output failed");
  const draco::Mesh& out_mesh = *decoded.value();
  const Decoded d = decode_points(out_mesh, dm.attribute(pos_id)->unique_id(),
                                  dm.attribute(nrm_id)->unique_id(), dm.attribute(fid_id)->unique_id());
  draco::AttributeQuantizationTransform qt;
  qt.ComputeParameters(*dm.attribute(pos_id), bits);
  Grid grid{{qt.min_value(0), qt.min_value(1), qt.min_value(2)},
            static_cast<float>((1u << bits) - 1) / qt.range()};
  std::vector<uint32_t> outline;
  const std::size_t failed = remap_outline(m, c.edges, d, grid, outline);
  if (failed) return Result<json>::failure(std::to_string(failed) + " outline edges not found after Draco");

  const std::size_t np = d.fid.size();
  float dlo[3] = {1e30f, 1e30f, 1e30f}, dhi[3] = {-1e30f, -1e30f, -1e30f};
  for (std::size_t i = 0; i < np; ++i)
    for (int k = 0; k < 3; ++k) {
      dlo[k] = std::min(dlo[k], d.pos[3 * i + k]);
      dhi[k] = std::max(dhi[k], d.pos[3 * i + k]);
    }

  // --- binary chunk and JSON.
  const int draco_view = add_view(views, bin, eb.data(), eb.size());
  const bool short_idx = np <= 65535;
  const int idx_type = short_idx ? gltf_enum::component_u16 : gltf_enum::component_u32;
  // A tile without edges (a terrain tile, a ground square wholly inside one
  // feature) has neither outline nor MERIAN_npr_edges: a bufferView may not be
  // empty (glTF 2.0).
  const bool has_edges = !outline.empty();
  int outline_view = -1;
  if (has_edges && short_idx) {
    std::vector<uint16_t> o16(outline.begin(), outline.end());
    outline_view = add_view(views, bin, o16.data(), o16.size() * 2);
  } else if (has_edges) {
    outline_view = add_view(views, bin, outline.data(), outline.size() * 4);
  }
  if (has_edges) views[outline_view]["target"] = gltf_enum::target_element_array_buffer;

  auto minmax = [](const float* a) { return json::array({a[0], a[1], a[2]}); };
  const std::size_t base = accessors.size();
  for (json a : json::array({
      {{"componentType", gltf_enum::component_f32}, {"count", np}, {"type", "VEC3"}, {"min", minmax(dlo)}, {"max", minmax(dhi)}},
      {{"componentType", gltf_enum::component_f32}, {"count", np}, {"type", "VEC3"}},
      // Generic Draco attributes: the accessor has the type Draco stores, as
      // KHR_draco_mesh_compression requires (CesiumJS sizes vertices by it).
      {{"componentType", gltf_enum::component_u16}, {"count", np}, {"type", "SCALAR"}},
      {{"componentType", idx_type}, {"count", d.tri.size()}, {"type", "SCALAR"}},
  }))
    accessors.push_back(std::move(a));
  if (has_edges)
    accessors.push_back({{"bufferView", outline_view}, {"componentType", idx_type}, {"count", outline.size()}, {"type", "SCALAR"}});
  // MERIAN_npr_edges: the outline accessor and a version; readers derive the records
  // from the decoded primitive (docs/tile-format.md "MERIAN_npr_edges").
  json npr = {{"indices", base + 4}, {"version", 2}};
  json attributes = {{"POSITION", base}, {"NORMAL", base + 1}, {"_FEATURE_ID_0", base + 2}};
  json draco_attributes = {{"POSITION", dm.attribute(pos_id)->unique_id()},
                           {"NORMAL", dm.attribute(nrm_id)->unique_id()},
                           {"_FEATURE_ID_0", dm.attribute(fid_id)->unique_id()}};
  // EXT_mesh_features: featureCount is the number of distinct ids the vertices carry;
  // rows without vertices (parts' outlines, no footprint) are in the table only.
  std::vector<uint8_t> has_vertex(c.features.size(), 0);
  for (uint32_t f : m.feature_ids)
    if (f < has_vertex.size()) has_vertex[f] = 1;
  const auto drawn_features = std::count(has_vertex.begin(), has_vertex.end(), 1);
  json feature_ids = json::array();
  if (table_set) feature_ids.push_back({{"featureCount", drawn_features}, {"attribute", 0}, {"propertyTable", 0}});
  if (has_surfaces) {
    // docs/tile-format.md "Surface tags": the second feature id set, no property table.
    accessors.push_back({{"componentType", gltf_enum::component_u8}, {"count", np}, {"type", "SCALAR"}});
    attributes["_FEATURE_ID_1"] = accessors.size() - 1;
    draco_attributes["_FEATURE_ID_1"] = dm.attribute(srf_id)->unique_id();
    feature_ids.push_back({{"featureCount", surface_count}, {"attribute", 1}, {"label", "surface"}});
  }
  json extensions = {{"KHR_draco_mesh_compression", {{"bufferView", draco_view}, {"attributes", draco_attributes}}},
                     {"EXT_mesh_features", {{"featureIds", feature_ids}}}};
  if (has_edges) extensions["CESIUM_primitive_outline"] = {{"indices", base + 4}}, extensions["MERIAN_npr_edges"] = npr;
  json primitive = {
      {"attributes", attributes},
      {"indices", base + 3},
      {"material", 0},
      {"mode", gltf_enum::mode_triangles},
      {"extensions", extensions}};
  // Shadow volumes: a marker only; readers derive the volume from this primitive's
  // decoded vertices and triangles (docs/tile-format.md "Shadow volumes").
  if (!c.shadow.indices.empty()) primitive["extensions"]["MERIAN_shadow_volume"] = {{"version", 2}};
  return Result<json>::success(std::move(primitive));
}

// The property table's columns of class "building" (schema()) for `rows`.
json building_properties(json& views, std::vector<uint8_t>& bin, const std::vector<FeatureRow>& rows) {
  json props = json::object();
  const std::pair<const char*, std::string FeatureRow::*> strings[] = {
      {"source_id", &FeatureRow::source_id}, {"name", &FeatureRow::name}, {"building", &FeatureRow::building},
      {"roof_shape", &FeatureRow::roof_shape}, {"roof_colour", &FeatureRow::roof_colour}, {"fallbacks", &FeatureRow::fallbacks}};
  for (const auto& [key, field] : strings)
    if (json p = string_property(views, bin, rows, field); !p.is_null()) props[key] = std::move(p);
  if (json p = vec2_array_property(views, bin, rows, &FeatureRow::entrances); !p.is_null()) props["entrances"] = std::move(p);
  props["height"] = scalar_property<float>(views, bin, rows, [](const FeatureRow& r) { return r.height; });
  props["min_height"] = scalar_property<float>(views, bin, rows, [](const FeatureRow& r) { return r.min_height; });
  props["levels"] = scalar_property<int16_t>(views, bin, rows, [](const FeatureRow& r) { return r.levels; });
  if (generalized(rows)) {
    for (const auto& [key, field] : {std::pair{"members", &FeatureRow::members}, std::pair{"landmark", &FeatureRow::landmark}})
      if (json p = string_property(views, bin, rows, field); !p.is_null()) props[key] = std::move(p);
    props["member_count"] = scalar_property<uint32_t>(views, bin, rows, [](const FeatureRow& r) { return r.member_count; });
  }
  return props;
}

// extensionsUsed of a glTF with these primitives, sorted (the order does not matter to readers, but to the bytes).
json used_extensions(const std::vector<const json*>& prims, std::initializer_list<const char*> more) {
  std::vector<std::string> used{"EXT_mesh_features", "EXT_structural_metadata", "KHR_draco_mesh_compression"};
  bool shadow = false;
  for (const json* p : prims) {
    if (p->at("extensions").contains("CESIUM_primitive_outline")) used.push_back("CESIUM_primitive_outline"), used.push_back("MERIAN_npr_edges");
    shadow = shadow || p->at("extensions").contains("MERIAN_shadow_volume");
  }
  for (const char* m : more) used.push_back(m);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  json out = json(used);
  // after the others, as tiles have always listed it
  if (shadow) out.push_back("MERIAN_shadow_volume");
  return out;
}

json material() {
  return json::array({{{"pbrMetallicRoughness",
                        {{"baseColorFactor", json::array({1.0, 1.0, 1.0, 1.0})}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}},
                       {"doubleSided", false}}});
}

// GLB container (glTF 2.0 §4.4): header, JSON chunk, BIN chunk.
std::vector<uint8_t> glb_bytes(const json& gltf, const std::vector<uint8_t>& bin) {
  std::string text = gltf.dump();
  while (text.size() % 4) text.push_back(' ');

  std::vector<uint8_t> glb;
  auto u32 = [&](uint32_t v) {
    uint8_t b[4];
    std::memcpy(b, &v, 4);
    glb.insert(glb.end(), b, b + 4);
  };
  const uint32_t total = 12 + 8 + static_cast<uint32_t>(text.size()) + 8 + static_cast<uint32_t>(bin.size());
  u32(0x46546C67);
  u32(2);
  u32(total);
  u32(static_cast<uint32_t>(text.size()));
  u32(0x4E4F534A);
  glb.insert(glb.end(), text.begin(), text.end());
  u32(static_cast<uint32_t>(bin.size()));
  u32(0x004E4942);
  glb.insert(glb.end(), bin.begin(), bin.end());
  return glb;
}

}  // namespace

int position_bits_for(double extent, double error) {
  for (int bits = 10; bits <= 20; ++bits)
    if (extent / ((1 << bits) - 1) <= 2 * error) return bits;
  return 20;
}

Result<std::vector<uint8_t>> write_glb(const TileContent& c, const EncodeOptions& opt) {
  if (c.features.size() > 65535) return Result<std::vector<uint8_t>>::failure("more than 65535 features in a tile");
  std::vector<uint8_t> bin;
  json views = json::array(), accessors = json::array();
  auto prim = encode_primitive(c, opt, true, views, bin, accessors);
  if (!prim.ok()) return Result<std::vector<uint8_t>>::failure(prim.errors.front());
  const json primitive = std::move(*prim.value);
  json props = building_properties(views, bin, c.features);
  align(bin, 8);
  json meshes = json::array({{{"primitives", json::array({primitive})}}});
  json used = used_extensions({&primitive}, {});
  json gltf = {
      {"asset", {{"version", "2.0"}, {"generator", "merian-tiler"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", json::array({0})}}})},
      {"nodes", json::array({{{"mesh", 0}}})},
      {"meshes", meshes},
      {"materials", material()},
      {"accessors", accessors},
      {"bufferViews", views},
      {"buffers", json::array({{{"byteLength", bin.size()}}})},
      {"extensionsUsed", used},
      {"extensionsRequired", json::array({"KHR_draco_mesh_compression"})},
      {"extensions",
       {{"EXT_structural_metadata",
         {{"schema", schema(generalized(c.features), std::any_of(c.features.begin(), c.features.end(),
                                                                   [](const FeatureRow& r) { return !r.entrances.empty(); }))},
          {"propertyTables", json::array({{{"class", "building"}, {"count", c.features.size()}, {"properties", props}}})}}}}},
  };
  return Result<std::vector<uint8_t>>::success(glb_bytes(gltf, bin));
}

// The property table's `kind` values (here, with the writer that puts them in tiles).
const char* tree_kind_name(TreeKind k) {
  static const char* names[kTreeKinds] = {"conifer", "broadleaf", "shrub"};
  return names[static_cast<int>(k)];
}

// Tree tiles (docs/tile-format.md "Trees"): EXT_mesh_gpu_instancing is in
// extensionsRequired as well as extensionsUsed, since a reader without it would
// draw one tree at the tile's origin instead of all of them (KhronosGroup/glTF
// issue 2402); EXT_instance_features only in extensionsUsed (without it the
// trees are still drawn, not picked).
Result<std::vector<uint8_t>> write_tree_glb(const TreeTileContent& t, const EncodeOptions& opt) {
  using R = Result<std::vector<uint8_t>>;
  if (t.rows.empty() || t.kinds.empty()) return R::failure("tree tile has no trees");
  if (t.rows.size() > 65535) return R::failure("more than 65535 trees in a tile");
  std::vector<uint8_t> bin;
  json views = json::array(), accessors = json::array(), meshes = json::array(), nodes = json::array(), scene = json::array();
  // the prototypes are unit-sized: their positions are as accurate as the tile's
  // at the largest scale an instance gives them
  double max_scale = 1;
  for (const Tree& r : t.rows) max_scale = std::max({max_scale, r.height, r.crown});
  EncodeOptions popt = opt;
  popt.position_error = opt.position_error / max_scale;
  std::vector<json> prims;
  auto instance_attribute = [&](const void* data, std::size_t bytes, int component, const char* type, std::size_t count) {
    const int v = add_view(views, bin, data, bytes);
    accessors.push_back({{"bufferView", v}, {"componentType", component}, {"count", count}, {"type", type}});
    return accessors.size() - 1;
  };
  for (const TreeInstances& k : t.kinds) {
    const std::size_t n = k.rows.size();
    if (k.translations.size() != 3 * n || k.rotations.size() != 4 * n || k.scales.size() != 3 * n)
      return R::failure("tree instances: attributes of different lengths");
    auto prim = encode_primitive(k.prototype, popt, false, views, bin, accessors);
    if (!prim.ok()) return R::failure("tree prototype: " + prim.errors.front());
    prims.push_back(std::move(*prim.value));
    meshes.push_back({{"primitives", json::array({prims.back()})}});
    json attributes = {
        {"TRANSLATION", instance_attribute(k.translations.data(), 4 * k.translations.size(), gltf_enum::component_f32, "VEC3", n)},
        {"ROTATION", instance_attribute(k.rotations.data(), 4 * k.rotations.size(), gltf_enum::component_f32, "VEC4", n)},
        {"SCALE", instance_attribute(k.scales.data(), 4 * k.scales.size(), gltf_enum::component_f32, "VEC3", n)},
        {"_FEATURE_ID_0", instance_attribute(k.rows.data(), 2 * n, gltf_enum::component_u16, "SCALAR", n)}};
    scene.push_back(nodes.size());
    nodes.push_back({{"mesh", meshes.size() - 1},
                     {"extensions",
                      {{"EXT_mesh_gpu_instancing", {{"attributes", attributes}}},
                       {"EXT_instance_features",
                        {{"featureIds", json::array({{{"featureCount", n}, {"attribute", 0}, {"propertyTable", 0}}})}}}}}});
  }
  // rows of class "building", as the ground's (building = "tree:<kind>", min_height 0):
  // every style and client that reads buildings reads trees alike
  std::vector<FeatureRow> rows(t.rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    rows[i].source_id = t.rows[i].source_id, rows[i].building = std::string("tree:") + tree_kind_name(t.rows[i].kind),
    rows[i].height = float(t.rows[i].height);
  json props = building_properties(views, bin, rows);
  align(bin, 8);
  std::vector<const json*> pp;
  for (const json& p : prims) pp.push_back(&p);
  json gltf = {
      {"asset", {{"version", "2.0"}, {"generator", "merian-tiler"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", scene}}})},
      {"nodes", nodes},
      {"meshes", meshes},
      {"materials", material()},
      {"accessors", accessors},
      {"bufferViews", views},
      {"buffers", json::array({{{"byteLength", bin.size()}}})},
      {"extensionsUsed", used_extensions(pp, {"EXT_instance_features", "EXT_mesh_gpu_instancing"})},
      {"extensionsRequired", json::array({"EXT_mesh_gpu_instancing", "KHR_draco_mesh_compression"})},
      {"extensions",
       {{"EXT_structural_metadata",
         {{"schema", schema(false, false)}, {"propertyTables", json::array({{{"class", "building"}, {"count", rows.size()}, {"properties", props}}})}}}}},
  };
  return R::success(glb_bytes(gltf, bin));
}

}  // namespace merian
