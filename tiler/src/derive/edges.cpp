// Principal edges (Döllner & Walther 2003, "Real-Time Expressive Rendering of
// City Models": edges of the model drawn as first-class objects). An edge of
// the triangle mesh is principal when it is a border (one triangle) or a
// crease: the dihedral angle between its two faces exceeds the threshold —
// a lower one where a roof face takes part, so ridges, hips, valleys and
// eaves of low-pitched roofs are drawn too — (so
// the diagonals of wall quads and cap triangulations, and the seams between
// nearly coplanar walls, are not drawn). Vertices are welded by exact
// position (the extruder emits bit-identical corners); each edge is reported
// as the two vertex indices of one of its triangles, so it is a triangle edge
// as CESIUM_primitive_outline requires.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "merian/pipeline.h"

namespace merian {
namespace {

struct Corner {
  uint32_t key[3];
  uint32_t vertex;
};
struct HalfEdge {
  uint32_t wa, wb;   // welded ids, wa < wb
  uint32_t tri;      // first index of the triangle
  uint32_t a, b;     // original vertex indices
};

}  // namespace

void derive_edges(const Mesh& m, std::size_t first, const EdgeOptions& opt, EdgeSet& edges) {
  // scratch kept across calls: this runs once per building
  thread_local std::vector<Corner> corners;
  thread_local std::vector<uint32_t> weld;
  thread_local std::vector<HalfEdge> hes;
  corners.clear();
  hes.clear();
  if (first >= m.indices.size()) return;
  uint32_t vmin = UINT32_MAX, vmax = 0;
  for (std::size_t i = first; i < m.indices.size(); ++i) vmin = std::min(vmin, m.indices[i]), vmax = std::max(vmax, m.indices[i]);
  for (uint32_t v = vmin; v <= vmax; ++v) {
    Corner c;
    std::memcpy(c.key, &m.positions[3 * v], 12);
    c.vertex = v;
    corners.push_back(c);
  }
  std::sort(corners.begin(), corners.end(), [](const Corner& a, const Corner& b) {
    return std::lexicographical_compare(a.key, a.key + 3, b.key, b.key + 3);
  });
  weld.assign(vmax - vmin + 1, 0);
  uint32_t id = 0;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    if (i > 0 && !std::equal(corners[i].key, corners[i].key + 3, corners[i - 1].key)) ++id;
    weld[corners[i].vertex - vmin] = id;
  }
  for (std::size_t t = first; t + 2 < m.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = m.indices[t + k], b = m.indices[t + (k + 1) % 3];
      uint32_t wa = weld[a - vmin], wb = weld[b - vmin];
      if (wa == wb) continue;  // degenerate
      if (wa > wb) std::swap(wa, wb);
      hes.push_back({wa, wb, static_cast<uint32_t>(t), a, b});
    }
  std::sort(hes.begin(), hes.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.wa != y.wa ? x.wa < y.wa : x.wb != y.wb ? x.wb < y.wb : x.tri < y.tri;
  });
  const double cos_max = std::cos(opt.crease_degrees * M_PI / 180.0);
  const double cos_roof = std::cos(opt.roof_crease_degrees * M_PI / 180.0);
  const bool tagged = m.surfaces.size() == m.vertex_count();
  auto roof = [&](uint32_t tri) { return tagged && m.surfaces[m.indices[tri]] == static_cast<uint8_t>(Surface::roof); };
  for (std::size_t i = 0; i < hes.size();) {
    std::size_t j = i + 1;
    while (j < hes.size() && hes[j].wa == hes[i].wa && hes[j].wb == hes[i].wb) ++j;
    bool draw;
    EdgeClass cls = EdgeClass::crease;
    if (j - i == 1) {
      draw = true;
      cls = EdgeClass::border;
    } else if (j - i == 2) {
      const float* n1 = &m.normals[3 * m.indices[hes[i].tri]];
      const float* n2 = &m.normals[3 * m.indices[hes[i + 1].tri]];
      const bool r = roof(hes[i].tri) || roof(hes[i + 1].tri);
      draw = n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2] < (r ? cos_roof : cos_max);
    } else {
      draw = true;  // non-manifold: always worth a stroke
    }
    if (draw) {
      edges.lines.push_back(hes[i].a);
      edges.lines.push_back(hes[i].b);
      edges.classes.push_back(cls);
    }
    i = j;
  }
}

}  // namespace merian
