// The shadow-volume primitive of a .glb (docs/tile-format.md "Shadow-volume
// primitive"): Draco with the main primitive's quantisation rule. Nothing
// beside the Draco buffer indexes its vertices, so Draco may reorder freely.
// The accessors' counts and POSITION bounds are those of the decoded mesh,
// found without decoding it: the counts from the encoder, the bounds through
// Draco's own quantiser (decoding took a third of this primitive's time).
#include <algorithm>

#include <draco/attributes/attribute_quantization_transform.h>
#include <draco/compression/encode.h>
#include <draco/core/quantization_utils.h>
#include <draco/mesh/mesh.h>

#include "gltf_enums.h"
#include "merian/shadow_volume.h"

namespace merian {
namespace {

// The bounds of the positions a decoder gives back (glTF 2.0 §5.1.1: min/max
// of the decoded values): the points of every face edgebreaker keeps (three
// distinct position values, draco::CornerTable::IsDegenerated; points on no
// such face are not encoded), each quantised and dequantised with the float
// operations of draco::AttributeQuantizationTransform, in the same order.
void decoded_bounds(const draco::Mesh& dm, int pos_id, int bits, float lo[3], float hi[3]) {
  const draco::PointAttribute& pa = *dm.attribute(pos_id);
  draco::AttributeQuantizationTransform qt;
  qt.ComputeParameters(pa, bits);
  const float max_q = static_cast<float>((1u << bits) - 1);
  draco::Quantizer quantizer;
  quantizer.Init(qt.range(), static_cast<int32_t>(max_q));
  draco::Dequantizer dequantizer;
  dequantizer.Init(qt.range(), static_cast<int32_t>(max_q));
  for (int k = 0; k < 3; ++k) lo[k] = 1e30f, hi[k] = -1e30f;
  for (draco::FaceIndex f(0); f < dm.num_faces(); ++f) {
    const auto& face = dm.face(f);
    const draco::AttributeValueIndex a = pa.mapped_index(face[0]), b = pa.mapped_index(face[1]), c = pa.mapped_index(face[2]);
    if (a == b || b == c || a == c) continue;
    for (const draco::AttributeValueIndex& v : {a, b, c}) {
      float p[3];
      pa.GetValue(v, p);
      for (int k = 0; k < 3; ++k) {
        const float d = dequantizer.DequantizeFloat(quantizer.QuantizeFloat(p[k] - qt.min_value(k))) + qt.min_value(k);
        lo[k] = std::min(lo[k], d), hi[k] = std::max(hi[k], d);
      }
    }
  }
}

}  // namespace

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
  enc.SetTrackEncodedProperties(true);
  draco::EncoderBuffer eb;
  if (auto st = enc.EncodeMeshToBuffer(dm, &eb); !st.ok()) {
    error = std::string("shadow volume draco encode: ") + st.error_msg();
    return nullptr;
  }
  while (bin.size() % 8) bin.push_back(0);
  views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", eb.size()}});
  const int view = static_cast<int>(views.size() - 1);
  bin.insert(bin.end(), eb.data(), eb.data() + eb.size());

  // Edgebreaker may split points at non-manifold spots and drops degenerate
  // faces: the counts are the encoder's account of what it wrote.
  const std::size_t np = enc.num_encoded_points();
  const std::size_t nf = enc.num_encoded_faces();
  float lo[3], hi[3];
  decoded_bounds(dm, pos_id, position_bits, lo, hi);
  const int a0 = static_cast<int>(accessors.size());
  accessors.push_back({{"componentType", gltf_enum::component_f32}, {"count", np}, {"type", "VEC3"},
                       {"min", {lo[0], lo[1], lo[2]}}, {"max", {hi[0], hi[1], hi[2]}}});
  accessors.push_back({{"componentType", gltf_enum::component_f32}, {"count", np}, {"type", "VEC3"}});
  // UINT16 as Draco stores it (KHR_draco_mesh_compression: the accessor matches the decoded data).
  accessors.push_back({{"componentType", gltf_enum::component_u16}, {"count", np}, {"type", "SCALAR"}});
  accessors.push_back({{"componentType", np <= 65535 ? gltf_enum::component_u16 : gltf_enum::component_u32}, {"count", 3 * nf}, {"type", "SCALAR"}});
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
