#include "test_meshes.h"

#include <set>
#include <utility>

#include "merian/pipeline.h"

namespace merian::test {

TileContent boxes(int n, float s, float spacing) {
  TileContent c;
  Mesh& m = c.mesh;
  // Faces as (normal, 4 corners CCW seen from outside), unit cube corners.
  struct Face { float n[3]; int v[4]; };
  const float corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                              {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const Face faces[6] = {{{0, 0, -1}, {0, 3, 2, 1}}, {{0, 0, 1}, {4, 5, 6, 7}},
                         {{0, -1, 0}, {0, 1, 5, 4}}, {{0, 1, 0}, {2, 3, 7, 6}},
                         {{-1, 0, 0}, {0, 4, 7, 3}}, {{1, 0, 0}, {1, 2, 6, 5}}};
  for (int b = 0; b < n; ++b) {
    const uint32_t base = static_cast<uint32_t>(m.vertex_count());
    for (const Face& f : faces) {
      const uint32_t fb = static_cast<uint32_t>(m.vertex_count());
      for (int k = 0; k < 4; ++k) {
        const float* p = corner[f.v[k]];
        m.positions.insert(m.positions.end(), {p[0] * s + b * spacing, p[1] * s * (1 + 0.1f * b), p[2] * s});
        m.normals.insert(m.normals.end(), {f.n[0], f.n[1], f.n[2]});
        m.feature_ids.push_back(static_cast<uint32_t>(b));
      }
      m.indices.insert(m.indices.end(), {fb, fb + 1, fb + 2, fb, fb + 2, fb + 3});
      // each face contributes its 4 border edges; the two faces meeting at an
      // edge both do, so keep only the edges of the bottom, top and two sides
      // that together cover all 12 edges once.
    }
    // bottom face (vertices base..base+3) and top face (base+4..base+7) give 8
    // edges; the 4 verticals come from the -y and +y faces.
    for (uint32_t k = 0; k < 4; ++k) {
      c.edges.lines.insert(c.edges.lines.end(), {base + k, base + (k + 1) % 4});
      c.edges.lines.insert(c.edges.lines.end(), {base + 4 + k, base + 4 + (k + 1) % 4});
      c.edges.classes.insert(c.edges.classes.end(), 2, EdgeClass::crease);
    }
    c.edges.lines.insert(c.edges.lines.end(), {base + 8 + 1, base + 8 + 2, base + 8 + 3, base + 8 + 0,
                                               base + 12 + 1, base + 12 + 2, base + 12 + 3, base + 12 + 0});
    c.edges.classes.insert(c.edges.classes.end(), 4, EdgeClass::crease);
    FeatureRow row;
    row.source_id = "way/" + std::to_string(100 + b);
    row.name = b % 2 ? "Näsilinna " + std::to_string(b) : "";
    row.building = "yes";
    row.height = s;
    row.levels = static_cast<int16_t>(b % 3 == 0 ? -1 : b);
    row.fallbacks = b == 1 ? "default_height" : "";
    c.features.push_back(row);
  }
  return c;
}

std::size_t outline_pairs_not_triangle_edges(const std::vector<uint32_t>& tris,
                                             const std::vector<uint32_t>& outline) {
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (std::size_t t = 0; t + 2 < tris.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = tris[t + k], b = tris[t + (k + 1) % 3];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  std::size_t bad = 0;
  for (std::size_t i = 0; i + 1 < outline.size(); i += 2) {
    uint32_t a = outline[i], b = outline[i + 1];
    if (!edges.count({std::min(a, b), std::max(a, b)})) ++bad;
  }
  return bad;
}

}  // namespace merian::test

#include <map>
#include <tuple>

namespace merian::test {

ClosedCheck check_closed(const std::vector<float>& pos, const std::vector<uint32_t>& fids,
                         const std::vector<uint32_t>& idx, long fid) {
  ClosedCheck r;
  std::map<std::tuple<float, float, float, uint32_t>, uint32_t> weld;
  auto id = [&](uint32_t v) {
    auto key = std::make_tuple(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], fids[v]);
    return weld.emplace(key, static_cast<uint32_t>(weld.size())).first->second;
  };
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (std::size_t t = 0; t + 2 < idx.size(); t += 3) {
    if (fid >= 0 && fids[idx[t]] != static_cast<uint32_t>(fid)) continue;
    ++r.triangles;
    const float* a = &pos[3 * idx[t]];
    const float* b = &pos[3 * idx[t + 1]];
    const float* c = &pos[3 * idx[t + 2]];
    r.volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
    for (int k = 0; k < 3; ++k) ++directed[{id(idx[t + k]), id(idx[t + (k + 1) % 3])}];
  }
  for (const auto& [e, n] : directed) {
    const auto rev = directed.find({e.second, e.first});
    const int back = rev == directed.end() ? 0 : rev->second;
    if (n + back != 2) ++r.edges_not_twice;
    if (n > 1) ++r.edges_same_direction;
  }
  return r;
}

}  // namespace merian::test
