// The MERIAN_npr_edges other-face normals (edge_extension.h), chosen against
// the decoded Draco vertices.
#include "edge_extension.h"

namespace merian {

std::vector<int8_t> encode_other_normals(const EdgeRecords& r, const std::vector<uint32_t>& pairs,
                                         const std::vector<float>& dn) {
  auto dot = [](const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  std::vector<int8_t> out(r.info.size() * 2);
  for (std::size_t e = 0; e < r.info.size(); ++e) {
    const float* na = &r.normal_a[3 * e];
    const float* nb = &r.normal_b[3 * e];
    const float* d = &dn[3 * pairs[2 * e]];
    // the decoded first vertex carries one face's normal; store the other one
    const float* other = dot(d, na) >= dot(d, nb) ? nb : na;
    oct_encode8(other, &out[2 * e]);
  }
  return out;
}

}  // namespace merian
