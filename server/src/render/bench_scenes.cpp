#include "bench_scenes.h"

#include <cmath>

namespace merian::render {

std::vector<std::array<float, 2>> ngon(int n, float r, float cx, float cy) {
  std::vector<std::array<float, 2>> out;
  for (int k = 0; k < n; ++k) {
    // start half a step off the x axis so that a square is axis-aligned
    const double a = 2 * M_PI * (k + 0.5) / n;
    out.push_back({cx + r * float(std::cos(a)), cy + r * float(std::sin(a))});
  }
  return out;
}

MeshData prism(const std::vector<std::array<float, 2>>& fp, float h, float feature, double crease_degrees) {
  MeshData m;
  const size_t n = fp.size();
  auto quad = [&](std::array<std::array<float, 3>, 4> c, std::array<float, 3> nrm) {
    const uint32_t b = uint32_t(m.positions.size() / 3);
    for (const auto& p : c) {
      m.positions.insert(m.positions.end(), p.begin(), p.end());
      m.normals.insert(m.normals.end(), nrm.begin(), nrm.end());
      m.feature_ids.push_back(feature);
    }
    m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  };
  std::vector<std::array<float, 3>> wall_n(n);
  for (size_t k = 0; k < n; ++k) {
    const auto& a = fp[k];
    const auto& b = fp[(k + 1) % n];
    const float dx = b[0] - a[0], dy = b[1] - a[1], l = std::hypot(dx, dy);
    wall_n[k] = {dy / l, -dx / l, 0};
    quad({{{a[0], a[1], 0}, {b[0], b[1], 0}, {b[0], b[1], h}, {a[0], a[1], h}}}, wall_n[k]);
  }
  // caps as fans (convex footprints only: these are test shapes)
  for (int top = 0; top < 2; ++top) {
    const uint32_t b = uint32_t(m.positions.size() / 3);
    for (size_t k = 0; k < n; ++k) {
      m.positions.insert(m.positions.end(), {fp[k][0], fp[k][1], top ? h : 0.0f});
      m.normals.insert(m.normals.end(), {0, 0, top ? 1.0f : -1.0f});
      m.feature_ids.push_back(feature);
    }
    for (uint32_t k = 1; k + 1 < n; ++k) {
      if (top) m.indices.insert(m.indices.end(), {b, b + k, b + k + 1});
      else m.indices.insert(m.indices.end(), {b, b + k + 1, b + k});
    }
  }
  const float cos_crease = float(std::cos(crease_degrees * M_PI / 180));
  auto edge = [&](std::array<float, 3> p0, std::array<float, 3> p1, std::array<float, 3> na, std::array<float, 3> nb,
                  unsigned info) {
    for (const auto* v : {&p0, &p1, &na, &nb}) m.edges.insert(m.edges.end(), v->begin(), v->end());
    m.edges.push_back(float(info));
  };
  unsigned seed = 0;
  auto info = [&](unsigned cls, bool smooth) { return cls | (smooth ? 8u : 0u) | ((seed++ * 2654435761u) >> 20) << 4; };
  for (size_t k = 0; k < n; ++k) {  // seam at fp[k] between wall k-1 and wall k
    const auto& a = wall_n[(k + n - 1) % n];
    const auto& b = wall_n[k];
    const bool smooth = a[0] * b[0] + a[1] * b[1] > cos_crease;
    edge({fp[k][0], fp[k][1], 0}, {fp[k][0], fp[k][1], h}, b, a, info(4, smooth));
  }
  for (size_t k = 0; k < n; ++k) {
    const auto& a = fp[k];
    const auto& b = fp[(k + 1) % n];
    edge({a[0], a[1], h}, {b[0], b[1], h}, wall_n[k], {0, 0, 1}, info(3, false));
  }
  for (size_t k = 0; k < n; ++k) {
    const auto& a = fp[k];
    const auto& b = fp[(k + 1) % n];
    edge({a[0], a[1], 0}, {b[0], b[1], 0}, wall_n[k], {0, 0, -1}, info(5, false));
  }
  return m;
}

}  // namespace merian::render
