// The surface the terrain leaves draw, for draping the ground features on it
// (docs/tile-format.md "Ground features"). The leaves' RTIN meshes sample the
// ground's own nodes, so their triangles are kept as grid node indices: the
// coordinates of a corner are computed one way (x0 + i × spacing) for every
// leaf, and the leaves' collinear border edges meet exactly where the draped
// features are cut along them. The RTIN bound lets a leaf's surface lie up to
// `--terrain-error` off the bilinear ground; draping on the leaves, not on the
// ground, keeps the features `lift` above what is drawn under them.
#include <algorithm>
#include <cmath>
#include <set>

#include "merian/pipeline.h"

namespace merian {

TerrainSurface terrain_surface(const Ground& g, const TerrainNode& root, const TerrainOptions& opt) {
  TerrainSurface s;
  if (g.flat() || root.size <= 0) return s;
  s.ground = &g;
  s.x0 = g.x0, s.y0 = g.y0, s.spacing = g.spacing, s.cells = opt.cells;
  // the leaves: nodes without children (terrain_tree keeps every node's first
  // child, so all of them lie at the deepest level)
  std::vector<const TerrainNode*> stack{&root}, leaves;
  while (!stack.empty()) {
    const TerrainNode* n = stack.back();
    stack.pop_back();
    if (n->children.empty()) leaves.push_back(n);
    for (const auto& k : n->children) stack.push_back(&k);
  }
  const double leaf_size = s.cells * s.spacing;
  for (const TerrainNode* n : leaves) {
    TerrainSurface::Leaf leaf;
    leaf.ix = int(std::lround((n->x0 - s.x0) / leaf_size));
    leaf.iy = int(std::lround((n->y0 - s.y0) / leaf_size));
    const TerrainMesh m = mesh_terrain(g, n->x0, n->y0, n->size, opt.cells, n->max_error, 0);
    const double cell = n->size / opt.cells;
    leaf.cells.assign(std::size_t(s.cells) * s.cells, {});
    for (std::size_t t = 0; t < m.surface_triangles; ++t) {
      std::array<int, 6> tri{};
      std::array<double, 3> z{};
      int i0 = s.cells, i1 = 0, j0 = s.cells, j1 = 0;
      for (int k = 0; k < 3; ++k) {
        const Vec3& v = m.vertices[m.indices[3 * t + k]];
        const int i = int(std::lround((v.x - n->x0) / cell)), j = int(std::lround((v.y - n->y0) / cell));
        tri[2 * k] = leaf.ix * s.cells + i, tri[2 * k + 1] = leaf.iy * s.cells + j, z[k] = v.z;
        i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j), j1 = std::max(j1, j);
      }
      const auto id = uint32_t(leaf.tris.size());
      leaf.tris.push_back(tri), leaf.z.push_back(z);
      for (int j = j0; j < std::max(j1, j0 + 1); ++j)
        for (int i = i0; i < std::max(i1, i0 + 1); ++i) leaf.cells[std::size_t(j) * s.cells + i].push_back(id);
    }
    s.leaves.push_back(std::move(leaf));
  }
  std::sort(s.leaves.begin(), s.leaves.end(),
            [](const auto& a, const auto& b) { return a.iy != b.iy ? a.iy < b.iy : a.ix < b.ix; });
  return s;
}

namespace {

const TerrainSurface::Leaf* find_leaf(const TerrainSurface& s, int ix, int iy) {
  auto it = std::lower_bound(s.leaves.begin(), s.leaves.end(), std::pair{iy, ix},
                             [](const TerrainSurface::Leaf& l, std::pair<int, int> k) { return l.iy != k.first ? l.iy < k.first : l.ix < k.second; });
  return it != s.leaves.end() && it->ix == ix && it->iy == iy ? &*it : nullptr;
}

// The leaves a point in grid units lies in: one, or two to four on their borders.
template <class F>
void leaves_at(const TerrainSurface& s, double u, double v, F f) {
  const double eps = 1e-7;
  const int xa = int(std::floor((u - eps) / s.cells)), xb = int(std::floor((u + eps) / s.cells));
  const int ya = int(std::floor((v - eps) / s.cells)), yb = int(std::floor((v + eps) / s.cells));
  for (int iy = ya; iy <= yb; ++iy)
    for (int ix = xa; ix <= xb; ++ix)
      if (const TerrainSurface::Leaf* l = find_leaf(s, ix, iy)) f(*l);
}

}  // namespace

SurfacePoint surface_at(const TerrainSurface& s, double x, double y) {
  SurfacePoint out;
  if (s.empty()) return out;
  const double u = (x - s.x0) / s.spacing, v = (y - s.y0) / s.spacing;
  leaves_at(s, u, v, [&](const TerrainSurface::Leaf& l) {
    const int ci = std::clamp(int(std::floor(u)) - l.ix * s.cells, 0, s.cells - 1);
    const int cj = std::clamp(int(std::floor(v)) - l.iy * s.cells, 0, s.cells - 1);
    for (uint32_t t : l.cells[std::size_t(cj) * s.cells + ci]) {
      const auto& p = l.tris[t];
      const double det = double(p[3] - p[5]) * (p[0] - p[4]) + double(p[4] - p[2]) * (p[1] - p[5]);
      const double l1 = (double(p[3] - p[5]) * (u - p[4]) + double(p[4] - p[2]) * (v - p[5])) / det;
      const double l2 = (double(p[5] - p[1]) * (u - p[4]) + double(p[0] - p[4]) * (v - p[5])) / det;
      const double l3 = 1 - l1 - l2;
      if (l1 < -1e-9 || l2 < -1e-9 || l3 < -1e-9) continue;
      const double z = l1 * l.z[t][0] + l2 * l.z[t][1] + l3 * l.z[t][2];
      if (out.on_leaf && z <= out.z) return;
      out.z = z, out.on_leaf = true;
      // the face's normal: (b − a) × (c − a) in metres, up
      const double ax = (p[2] - p[0]) * s.spacing, ay = (p[3] - p[1]) * s.spacing, az = l.z[t][1] - l.z[t][0];
      const double bx = (p[4] - p[0]) * s.spacing, by = (p[5] - p[1]) * s.spacing, bz = l.z[t][2] - l.z[t][0];
      Vec3 n{ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx};
      const double len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
      out.normal = n.z < 0 ? Vec3{-n.x / len, -n.y / len, -n.z / len} : Vec3{n.x / len, n.y / len, n.z / len};
      return;
    }
  });
  if (!out.on_leaf && s.ground) out.z = ground_height(*s.ground, x, y);
  return out;
}

std::vector<std::array<Vec2, 2>> surface_edges(const TerrainSurface& s, const Box& box) {
  std::vector<std::array<Vec2, 2>> out;
  if (s.empty() || box.empty()) return out;
  const double u0 = (box.lo.x - s.x0) / s.spacing, u1 = (box.hi.x - s.x0) / s.spacing;
  const double v0 = (box.lo.y - s.y0) / s.spacing, v1 = (box.hi.y - s.y0) / s.spacing;
  auto at = [&](int i, int j) { return Vec2{s.x0 + i * s.spacing, s.y0 + j * s.spacing}; };
  for (const auto& l : s.leaves) {
    const int li = l.ix * s.cells, lj = l.iy * s.cells;
    if (li > u1 || li + s.cells < u0 || lj > v1 || lj + s.cells < v0) continue;
    std::set<std::array<int, 4>> seen;
    for (const auto& p : l.tris) {
      const int i0 = std::min({p[0], p[2], p[4]}), i1 = std::max({p[0], p[2], p[4]});
      const int j0 = std::min({p[1], p[3], p[5]}), j1 = std::max({p[1], p[3], p[5]});
      if (i0 > u1 || i1 < u0 || j0 > v1 || j1 < v0) continue;
      for (int k = 0; k < 3; ++k) {
        std::array<int, 4> e{p[2 * k], p[2 * k + 1], p[(2 * k + 2) % 6], p[(2 * k + 3) % 6]};
        if (std::pair{e[2], e[3]} < std::pair{e[0], e[1]}) e = {e[2], e[3], e[0], e[1]};
        if (seen.insert(e).second) out.push_back({at(e[0], e[1]), at(e[2], e[3])});
      }
    }
  }
  return out;
}

}  // namespace merian
