// MERIAN_npr_edges records (pipeline.h derive_edge_records, docs/tile-format.md
// "MERIAN_npr_edges"). Classification from geometry only, so that LoD1 prisms
// and LoD2 roofs get the same treatment: a face is roof (n·up > 0.3), bottom (< -0.3) or wall; a roof–roof edge is a valley if
// concave, else a ridge if horizontal, else a hip; roof–wall is an eave if
// horizontal, else a verge (gable); anything touching a bottom face is
// footprint; wall–wall a wall corner; one face a border.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "merian/facade.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

struct Half {
  uint32_t wa, wb;  // welded ids, wa < wb
  uint32_t tri;     // first index of the triangle
};

const float* normal_of(const Mesh& m, uint32_t tri) { return &m.normals[3 * m.indices[tri]]; }

float dot3(const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

// FNV-1a 32 over the source id, then mixed with the edge index (murmur3 fmix).
uint32_t seed_of(const std::string& source_id, uint32_t k) {
  uint32_t h = 2166136261u;
  for (unsigned char ch : source_id) h = (h ^ ch) * 16777619u;
  h ^= k * 0x9E3779B9u;
  h ^= h >> 16;
  h *= 0x85EBCA6Bu;
  h ^= h >> 13;
  h *= 0xC2B2AE35u;
  h ^= h >> 16;
  return h;
}

namespace {

NprEdgeClass classify(const Mesh& m, uint32_t a, uint32_t b, const float* na, const float* nb, bool border,
                      const float* third_b) {
  if (border) return NprEdgeClass::border;
  auto kind = [](const float* n) { return n[1] > 0.3f ? 2 : n[1] < -0.3f ? 0 : 1; };  // glTF y up
  const int ka = kind(na), kb = kind(nb);
  const float* pa = &m.positions[3 * a];
  const float* pb = &m.positions[3 * b];
  float d[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
  const float len = std::sqrt(dot3(d, d));
  const bool horizontal = len > 0 && std::fabs(d[1]) / len < 0.14f;  // within 8°
  if (ka == 0 || kb == 0) return NprEdgeClass::footprint;
  if (ka == 1 && kb == 1) return NprEdgeClass::wall_corner;
  if (ka == 2 && kb == 2) {
    // concave when the other face's far corner lies in front of this face's plane
    const float e[3] = {third_b[0] - pa[0], third_b[1] - pa[1], third_b[2] - pa[2]};
    if (dot3(na, e) > 1e-4f * len) return NprEdgeClass::valley;
    return horizontal ? NprEdgeClass::ridge : NprEdgeClass::hip;
  }
  return horizontal ? NprEdgeClass::eave : NprEdgeClass::verge;
}

}  // namespace

EdgeRecords derive_edge_records(const TileContent& c, double smooth_min_degrees) {
  const Mesh& m = c.mesh;
  const uint32_t nv = static_cast<uint32_t>(m.vertex_count());
  EdgeRecords r;
  // Weld vertices by (feature, exact position): the model stages emit
  // bit-identical corners, and buildings never share edges.
  struct Key {
    uint32_t f, p[3], v;
  };
  std::vector<Key> keys(nv);
  for (uint32_t v = 0; v < nv; ++v) {
    keys[v].f = m.feature_ids[v];
    std::memcpy(keys[v].p, &m.positions[3 * v], 12);
    keys[v].v = v;
  }
  auto tuple = [](const Key& k) { return std::array<uint32_t, 4>{k.f, k.p[0], k.p[1], k.p[2]}; };
  std::sort(keys.begin(), keys.end(), [&](const Key& x, const Key& y) { return tuple(x) < tuple(y); });
  std::vector<uint32_t> weld(nv);
  uint32_t id = 0;
  for (uint32_t i = 0; i < nv; ++i) {
    if (i > 0 && tuple(keys[i]) != tuple(keys[i - 1])) ++id;
    weld[keys[i].v] = id;
  }
  std::vector<Half> hes;
  hes.reserve(m.indices.size());
  for (uint32_t t = 0; t + 2 < m.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      uint32_t wa = weld[m.indices[t + k]], wb = weld[m.indices[t + (k + 1) % 3]];
      if (wa == wb) continue;
      if (wa > wb) std::swap(wa, wb);
      hes.push_back({wa, wb, t});
    }
  std::sort(hes.begin(), hes.end(), [](const Half& x, const Half& y) {
    return x.wa != y.wa ? x.wa < y.wa : x.wb != y.wb ? x.wb < y.wb : x.tri < y.tri;
  });
  auto group = [&](uint32_t wa, uint32_t wb) {
    if (wa > wb) std::swap(wa, wb);
    auto lo = std::lower_bound(hes.begin(), hes.end(), Half{wa, wb, 0}, [](const Half& x, const Half& y) {
      return x.wa != y.wa ? x.wa < y.wa : x.wb < y.wb;
    });
    auto hi = lo;
    while (hi != hes.end() && hi->wa == wa && hi->wb == wb) ++hi;
    return std::make_pair(lo, hi);
  };
  auto third = [&](uint32_t tri, uint32_t wa, uint32_t wb) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.indices[tri + k];
      if (weld[v] != wa && weld[v] != wb) return &m.positions[3 * v];
    }
    return &m.positions[3 * m.indices[tri]];
  };
  auto holds = [&](uint32_t tri, uint32_t a, uint32_t b) {
    const uint32_t* t = &m.indices[tri];
    return (t[0] == a || t[1] == a || t[2] == a) && (t[0] == b || t[1] == b || t[2] == b);
  };
  std::vector<uint32_t> per_feature(c.features.size() + 1, 0);
  std::vector<uint8_t> used(hes.size(), 0);
  auto add = [&](uint32_t a, uint32_t b, uint32_t tri_a, const Half* other, bool smooth) {
    const float* na = normal_of(m, tri_a);
    const float* nb = other ? normal_of(m, other->tri) : na;
    const float* tb = other ? third(other->tri, weld[a], weld[b]) : nullptr;
    const NprEdgeClass cls = classify(m, a, b, na, nb, !other, tb);
    const uint32_t f = m.feature_ids[a];
    const std::string& sid = f < c.features.size() ? c.features[f].source_id : std::string();
    const uint32_t k = per_feature[std::min<std::size_t>(f, c.features.size())]++;
    const uint32_t seed = seed_of(sid, k) & 0xFFFu;
    r.normal_a.insert(r.normal_a.end(), na, na + 3);
    r.normal_b.insert(r.normal_b.end(), nb, nb + 3);
    r.info.push_back(static_cast<uint16_t>(static_cast<uint32_t>(cls) | (smooth ? 8u : 0u) | seed << 4));
  };
  // Outline edges: face A is a triangle holding the pair itself, face B the
  // other triangle of the seam (for a non-manifold seam the most different one).
  for (std::size_t i = 0; i + 1 < c.edges.lines.size(); i += 2) {
    const uint32_t a = c.edges.lines[i], b = c.edges.lines[i + 1];
    auto [lo, hi] = group(weld[a], weld[b]);
    const Half* fa = nullptr;
    for (auto it = lo; it != hi; ++it) {
      used[static_cast<std::size_t>(it - hes.begin())] = 1;
      if (!fa && holds(it->tri, a, b)) fa = &*it;
    }
    if (!fa) fa = lo != hi ? &*lo : nullptr;
    const Half* fb = nullptr;
    float best = 2;
    for (auto it = lo; it != hi; ++it) {
      if (&*it == fa) continue;
      const float dd = fa ? dot3(normal_of(m, fa->tri), normal_of(m, it->tri)) : 0;
      if (dd < best) best = dd, fb = &*it;
    }
    // A pair that is no triangle edge at all cannot happen (derive_edges emits
    // triangle edges); keep the record count equal to the outline anyway.
    const uint32_t tri_a = fa ? fa->tri : 0;
    add(a, b, tri_a, fb, false);
  }
  // Smooth seams: manifold, not outline, dihedral at least smooth_min_degrees.
  const float cos_min = static_cast<float>(std::cos(smooth_min_degrees * M_PI / 180.0));
  for (std::size_t i = 0; i < hes.size();) {
    std::size_t j = i + 1;
    while (j < hes.size() && hes[j].wa == hes[i].wa && hes[j].wb == hes[i].wb) ++j;
    if (j - i == 2 && !used[i] && dot3(normal_of(m, hes[i].tri), normal_of(m, hes[i + 1].tri)) < cos_min) {
      // the pair as vertex indices of triangle i
      uint32_t a = 0, b = 0;
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = m.indices[hes[i].tri + k];
        if (weld[v] == hes[i].wa) a = v;
        if (weld[v] == hes[i].wb) b = v;
      }
      r.smooth.lines.insert(r.smooth.lines.end(), {a, b});
      r.smooth.classes.push_back(EdgeClass::crease);
      add(a, b, hes[i].tri, &hes[i + 1], true);
    }
    i = j;
  }
  return r;
}

}  // namespace merian
