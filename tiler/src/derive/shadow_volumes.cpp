// Light-independent shadow-volume meshes (include/merian/shadow_volume.h has
// the form and its references). Per building: weld vertices by position, check
// that the triangles form a closed, consistently oriented 2-manifold (each
// edge once in each direction), then emit caps and one degenerate quad per
// crease edge. Vertices are shared by (welded position, face normal), so a
// quad reuses the caps' vertices and costs only six indices.
#include "merian/shadow_volume.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace merian {
namespace {

struct Key3 {
  int64_t v[3];
  bool operator==(const Key3& o) const { return v[0] == o.v[0] && v[1] == o.v[1] && v[2] == o.v[2]; }
};
struct Key3Hash {
  std::size_t operator()(const Key3& k) const {
    uint64_t h = 1469598103934665603ull;
    for (int64_t x : k.v) h = (h ^ static_cast<uint64_t>(x)) * 1099511628211ull;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
};

struct HalfEdge {
  uint32_t lo, hi;  // welded vertex ids, lo < hi
  uint32_t tri;
  bool forward;     // the triangle runs lo → hi
  bool operator<(const HalfEdge& o) const {
    return lo != o.lo ? lo < o.lo : hi != o.hi ? hi < o.hi : tri < o.tri;
  }
};

// Welded ids of one building's triangles; `snap` 0 welds identical floats only.
std::vector<uint32_t> weld(const Mesh& m, const std::vector<uint32_t>& tris, double snap,
                           std::vector<uint32_t>& rep) {
  std::unordered_map<Key3, uint32_t, Key3Hash> ids;
  std::vector<uint32_t> out;
  out.reserve(tris.size() * 3);
  rep.clear();
  for (uint32_t t : tris) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.indices[3 * t + k];
      const float* p = &m.positions[3 * v];
      Key3 key;
      for (int c = 0; c < 3; ++c) {
        if (snap > 0) {
          key.v[c] = static_cast<int64_t>(std::llround(p[c] / snap));
        } else {
          uint32_t bits;
          std::memcpy(&bits, &p[c], 4);
          key.v[c] = bits;
        }
      }
      auto [it, fresh] = ids.try_emplace(key, static_cast<uint32_t>(rep.size()));
      if (fresh) rep.push_back(v);
      out.push_back(it->second);
    }
  }
  return out;
}

// Drops triangles that welding made degenerate (a repeated vertex): their two
// remaining edges run both ways and cancel, so closedness is unaffected.
void drop_degenerate(std::vector<uint32_t>& w, std::vector<uint32_t>& tris) {
  std::size_t j = 0;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const uint32_t a = w[3 * t], b = w[3 * t + 1], c = w[3 * t + 2];
    if (a == b || b == c || a == c) continue;
    w[3 * j] = a, w[3 * j + 1] = b, w[3 * j + 2] = c;
    tris[j++] = tris[t];
  }
  tris.resize(j);
  w.resize(3 * j);
}

// Half-edges sorted by undirected edge; empty if not a closed oriented manifold.
std::vector<HalfEdge> manifold_edges(const std::vector<uint32_t>& w) {
  std::vector<HalfEdge> he;
  he.reserve(w.size());
  for (uint32_t t = 0; t < w.size() / 3; ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = w[3 * t + k], b = w[3 * t + (k + 1) % 3];
      he.push_back({std::min(a, b), std::max(a, b), t, a < b});
    }
  std::sort(he.begin(), he.end());
  if (he.empty() || he.size() % 2) return {};
  for (std::size_t i = 0; i < he.size(); i += 2) {
    const auto& x = he[i];
    const auto& y = he[i + 1];
    if (x.lo != y.lo || x.hi != y.hi || x.forward == y.forward) return {};
    if (i + 2 < he.size() && he[i + 2].lo == x.lo && he[i + 2].hi == x.hi) return {};
  }
  return he;
}

}  // namespace

bool closed_two_manifold(const std::vector<uint32_t>& triangles) {
  return triangles.empty() || !manifold_edges(triangles).empty();
}

ShadowStats derive_shadow_volumes(const Mesh& mesh, const ShadowOptions& opt, Mesh& out,
                                  std::vector<uint32_t>* left_out_ids) {
  ShadowStats st;
  if (!opt.enabled) return st;
  // triangles by building, in feature id order
  std::vector<std::vector<uint32_t>> by_feature;
  for (uint32_t t = 0; t < mesh.indices.size() / 3; ++t) {
    const uint32_t f = mesh.feature_ids[mesh.indices[3 * t]];
    if (f >= by_feature.size()) by_feature.resize(f + 1);
    by_feature[f].push_back(t);
  }
  std::vector<uint32_t> rep;
  for (uint32_t f = 0; f < by_feature.size(); ++f) {
    std::vector<uint32_t> tris = by_feature[f];
    if (tris.empty()) continue;
    std::vector<uint32_t> w = weld(mesh, tris, 0, rep);
    drop_degenerate(w, tris);
    std::vector<HalfEdge> he = manifold_edges(w);
    bool repaired = false;
    if (he.empty() && opt.weld > 0) {
      tris = by_feature[f];
      w = weld(mesh, tris, opt.weld, rep);
      drop_degenerate(w, tris);
      he = manifold_edges(w);
      repaired = !he.empty();
    }
    if (he.empty()) {
      ++st.left_out;
      if (left_out_ids) left_out_ids->push_back(f);
      continue;
    }
    ++st.casters;
    if (repaired) ++st.repaired;

    // face normal per triangle: the mesh's flat normal when it agrees with the
    // winding (exact bits, so coplanar triangles share vertices), else the
    // geometric one — the extrusion test must follow the winding.
    std::vector<std::array<float, 3>> fn(tris.size());
    for (std::size_t t = 0; t < tris.size(); ++t) {
      const float* p[3];
      for (int k = 0; k < 3; ++k) p[k] = &mesh.positions[3 * rep[w[3 * t + k]]];
      double e1[3], e2[3], n[3];
      for (int c = 0; c < 3; ++c) e1[c] = p[1][c] - p[0][c], e2[c] = p[2][c] - p[0][c];
      n[0] = e1[1] * e2[2] - e1[2] * e2[1];
      n[1] = e1[2] * e2[0] - e1[0] * e2[2];
      n[2] = e1[0] * e2[1] - e1[1] * e2[0];
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      const float* mn = &mesh.normals[3 * mesh.indices[3 * tris[t]]];
      const double dot = len > 0 ? (n[0] * mn[0] + n[1] * mn[1] + n[2] * mn[2]) / len : 1;
      if (dot > 0.9999 || len == 0) fn[t] = {mn[0], mn[1], mn[2]};
      else fn[t] = {static_cast<float>(n[0] / len), static_cast<float>(n[1] / len), static_cast<float>(n[2] / len)};
    }
    // output vertices by (welded id, normal bits)
    struct VKey {
      uint32_t w, n[3];
      bool operator==(const VKey& o) const { return w == o.w && n[0] == o.n[0] && n[1] == o.n[1] && n[2] == o.n[2]; }
    };
    struct VHash {
      std::size_t operator()(const VKey& k) const {
        uint64_t h = k.w * 0x9E3779B97F4A7C15ull;
        for (uint32_t x : k.n) h = (h ^ x) * 1099511628211ull;
        return static_cast<std::size_t>(h ^ (h >> 29));
      }
    };
    std::unordered_map<VKey, uint32_t, VHash> verts;
    auto vertex = [&](uint32_t wid, const std::array<float, 3>& n) {
      VKey k{wid, {}};
      std::memcpy(k.n, n.data(), 12);
      auto [it, fresh] = verts.try_emplace(k, static_cast<uint32_t>(out.feature_ids.size()));
      if (fresh) {
        const float* p = &mesh.positions[3 * rep[wid]];
        out.positions.insert(out.positions.end(), p, p + 3);
        out.normals.insert(out.normals.end(), n.begin(), n.end());
        out.feature_ids.push_back(f);
      }
      return it->second;
    };
    for (std::size_t t = 0; t < tris.size(); ++t)
      for (int k = 0; k < 3; ++k) out.indices.push_back(vertex(w[3 * t + k], fn[t]));
    for (std::size_t i = 0; i < he.size(); i += 2) {
      // x is the half-edge of face 1 running a → b; y of face 2 runs b → a
      const HalfEdge& x = he[i].forward ? he[i] : he[i + 1];
      const HalfEdge& y = he[i].forward ? he[i + 1] : he[i];
      const auto& n1 = fn[x.tri];
      const auto& n2 = fn[y.tri];
      if (n1 == n2) continue;  // coplanar: never a silhouette
      const uint32_t a = x.lo, b = x.hi;
      const uint32_t a1 = vertex(a, n1), b1 = vertex(b, n1), a2 = vertex(a, n2), b2 = vertex(b, n2);
      // face 1 runs a → b, so the side quad runs b → a → (a, b extruded):
      // outward whichever of the two faces is the lit one
      out.indices.insert(out.indices.end(), {b1, a1, a2, b1, a2, b2});
      ++st.quads;
    }
  }
  return st;
}

}  // namespace merian
