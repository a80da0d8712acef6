// The shadow-volume primitive of a .glb (docs/tile-format.md "Shadow-volume
// primitive"): Draco with the main primitive's quantisation rule. Nothing
// beside the Draco buffer indexes its vertices, so Draco may reorder freely.
#include <algorithm>

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include "gltf_enums.h"
#include "merian/shadow_volume.h"

namespace merian {

nlohmann::json write_shadow_primitive(const Mesh& s, int position_bits, int normal_bits, int speed,
                                      nlohmann::json& views, nlohmann::json& accessors,
                                      std::vector<uint8_t>& bin, std::string& error) {
  const std::size_t nv = s.vertex_count();
  draco::Mesh dm;
  dm.set_num_points(static_cast<uint32_t>(nv));
  auto add = [&](draco::GeometryAttribute::Type type, int comps, draco::DataType dt, const void* data) {
    draco::GeometryAttribute ga;
    const int size = static_cast<int>(draco::DataTypeLength(dt)) * comps;
    ga.Init(type, nullptr, static_cast<int8_t>(comps), dt, false, size, 0);
    const int id = dm.AddAttribute(ga, true, static_cast<uint32_t>(nv));
    auto* att = dm.attribute(id);
    const auto* bytes = static_cast<const uint8_t*>(data);
    for (std::size_t i = 0; i < nv; ++i)
      att->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)), bytes + i * size);
    return id;
  };
  std::vector<uint16_t> fid(s.feature_ids.begin(), s.feature_ids.end());
  const int pos_id = add(draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32, s.positions.data());
  const int nrm_id = add(draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32, s.normals.data());
  const int fid_id = add(draco::GeometryAttribute::GENERIC, 1, draco::DT_UINT16, fid.data());
  dm.SetNumFaces(s.indices.size() / 3);
  for (std::size_t t = 0; t < s.indices.size() / 3; ++t)
    dm.SetFace(draco::FaceIndex(static_cast<uint32_t>(t)),
               {draco::PointIndex(s.indices[3 * t]), draco::PointIndex(s.indices[3 * t + 1]),
                draco::PointIndex(s.indices[3 * t + 2])});
  draco::Encoder enc;
  enc.SetAttributeQuantization(draco::GeometryAttribute::POSITION, position_bits);
  enc.SetAttributeQuantization(draco::GeometryAttribute::NORMAL, normal_bits);
  enc.SetSpeedOptions(speed, speed);
  enc.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  draco::EncoderBuffer eb;
  if (auto st = enc.EncodeMeshToBuffer(dm, &eb); !st.ok()) {
    error = std::string("shadow volume draco encode: ") + st.error_msg();
    return nullptr;
  }
  while (bin.size() % 8) bin.push_back(0);
  views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", eb.size()}});
  const int view = static_cast<int>(views.size() - 1);
  bin.insert(bin.end(), eb.data(), eb.data() + eb.size());

  // Edgebreaker may split points at non-manifold spots: counts and POSITION
  // min/max (glTF 2.0 §5.1.1) come from decoding what was written.
  draco::DecoderBuffer db;
  db.Init(eb.data(), eb.size());
  draco::Decoder dec;
  auto decoded = dec.DecodeMeshFromBuffer(&db);
  if (!decoded.ok()) {
    error = "shadow volume: draco decode of own output failed";
    return nullptr;
  }
  const draco::Mesh& d = *decoded.value();
  const auto* pa = d.GetAttributeByUniqueId(dm.attribute(pos_id)->unique_id());
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (draco::PointIndex p(0); p < d.num_points(); ++p) {
    float v[3];
    pa->ConvertValue<float>(pa->mapped_index(p), 3, v);
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
  }
  const std::size_t np = d.num_points();
  const int a0 = static_cast<int>(accessors.size());
  accessors.push_back({{"componentType", gltf_enum::component_f32}, {"count", np}, {"type", "VEC3"},
                       {"min", {lo[0], lo[1], lo[2]}}, {"max", {hi[0], hi[1], hi[2]}}});
  accessors.push_back({{"componentType", gltf_enum::component_f32}, {"count", np}, {"type", "VEC3"}});
  // UINT16 as Draco stores it (KHR_draco_mesh_compression: the accessor matches the decoded data).
  accessors.push_back({{"componentType", gltf_enum::component_u16}, {"count", np}, {"type", "SCALAR"}});
  accessors.push_back({{"componentType", np <= 65535 ? gltf_enum::component_u16 : gltf_enum::component_u32}, {"count", 3 * d.num_faces()}, {"type", "SCALAR"}});
  return {{"attributes", {{"POSITION", a0}, {"NORMAL", a0 + 1}, {"_FEATURE_ID_0", a0 + 2}}},
          {"indices", a0 + 3},
          {"mode", gltf_enum::mode_triangles},
          {"extensions",
           {{"KHR_draco_mesh_compression",
             {{"bufferView", view},
              {"attributes",
               {{"POSITION", dm.attribute(pos_id)->unique_id()},
                {"NORMAL", dm.attribute(nrm_id)->unique_id()},
                {"_FEATURE_ID_0", dm.attribute(fid_id)->unique_id()}}}}},
            {"MERIAN_shadow_volume", {{"version", 1}}}}}};
}

}  // namespace merian
