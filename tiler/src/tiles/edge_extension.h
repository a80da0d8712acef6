// Encoding of MERIAN_npr_edges (docs/tile-format.md): the records come from
// derive_edge_records (pipeline.h); this is how the writer stores their
// other-face normals and how the reader decodes them. Internal to
// merian_tiles_io.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "merian/model.h"

namespace merian {

// The other-face normal of each edge as int8 octahedral pairs (VEC2 BYTE
// normalized), choosing per edge the one that is NOT the normal of the decoded
// first vertex (`decoded_pairs` index `decoded_normals`).
std::vector<int8_t> encode_other_normals(const EdgeRecords& r, const std::vector<uint32_t>& decoded_pairs,
                                         const std::vector<float>& decoded_normals);

// Octahedral unit-vector encoding (Meyer et al. 2010, "On Floating-Point
// Normal Vectors"), snorm8 per component.
inline void oct_encode8(const float n[3], int8_t out[2]) {
  const float l1 = std::fabs(n[0]) + std::fabs(n[1]) + std::fabs(n[2]);
  float x = l1 > 0 ? n[0] / l1 : 0, y = l1 > 0 ? n[1] / l1 : 0;
  if (n[2] < 0) {
    const float ox = x, oy = y;
    x = (1 - std::fabs(oy)) * (ox >= 0 ? 1.f : -1.f);
    y = (1 - std::fabs(ox)) * (oy >= 0 ? 1.f : -1.f);
  }
  out[0] = static_cast<int8_t>(std::lround(std::clamp(x, -1.f, 1.f) * 127));
  out[1] = static_cast<int8_t>(std::lround(std::clamp(y, -1.f, 1.f) * 127));
}

inline void oct_decode8(const int8_t in[2], float n[3]) {
  float x = std::max(in[0] / 127.f, -1.f), y = std::max(in[1] / 127.f, -1.f);
  const float z = 1 - std::fabs(x) - std::fabs(y);
  const float t = std::max(-z, 0.f);
  x += x >= 0 ? -t : t;
  y += y >= 0 ? -t : t;
  const float len = std::sqrt(x * x + y * y + z * z);
  n[0] = x / len, n[1] = y / len, n[2] = z / len;
}

}  // namespace merian
