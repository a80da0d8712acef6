// Terrain meshes of the ground (docs/tile-format.md "Terrain tiles"): a right-
// triangulated irregular network (RTIN; Evans, Kirkpatrick & Townsend 2001,
// "Right-triangulated irregular networks", Algorithmica 30) over a square of
// (cells + 1)² ground samples. Each right triangle splits at the midpoint of
// its hypotenuse; a midpoint's error is the triangle's exact error (the
// largest |plane − sample| over the samples it covers; the midpoint's own
// interpolation error alone lets errors add up over levels) and the errors of
// the midpoints below it, taken over both triangles that share the hypotenuse,
// so splitting where the error exceeds the bound gives a conforming mesh (no
// T-junctions inside a tile) whose every triangle is within the bound. Across tile borders the
// meshes need not share vertices: skirts hang from every border edge.
#include <algorithm>
#include <cmath>

#include "merian/pipeline.h"

namespace merian {
namespace {

struct Tri {
  int ax, ay, bx, by, rx, ry;  // hypotenuse a-b, right angle at r (grid units)
};

bool splittable(const Tri& t) { return ((t.ax + t.bx) % 2 == 0) && ((t.ay + t.by) % 2 == 0) && (t.ax != t.bx || t.ay != t.by); }
Tri child1(const Tri& t) {
  const int mx = (t.ax + t.bx) / 2, my = (t.ay + t.by) / 2;
  return {t.rx, t.ry, t.ax, t.ay, mx, my};
}
Tri child2(const Tri& t) {
  const int mx = (t.ax + t.bx) / 2, my = (t.ay + t.by) / 2;
  return {t.bx, t.by, t.rx, t.ry, mx, my};
}

}  // namespace

TerrainMesh mesh_terrain(const Ground& g, double x0, double y0, double size, int cells, double max_error,
                         double skirt) {
  TerrainMesh out;
  const int n = cells + 1;
  const double cell = size / cells;
  std::vector<double> h(std::size_t(n) * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) h[std::size_t(j) * n + i] = ground_height(g, x0 + i * cell, y0 + j * cell);
  auto H = [&](int i, int j) { return h[std::size_t(j) * n + i]; };

  // errors per midpoint, finest triangles first (deepest level first)
  std::vector<std::vector<Tri>> levels;
  std::vector<Tri> cur{{0, 0, cells, cells, cells, 0}, {cells, cells, 0, 0, 0, cells}};
  while (!cur.empty()) {
    levels.push_back(cur);
    std::vector<Tri> next;
    for (const Tri& t : cur)
      if (splittable(t)) next.push_back(child1(t)), next.push_back(child2(t));
    cur.swap(next);
  }
  std::vector<float> err(h.size(), 0.0f);
  auto mid_err = [&](const Tri& t) {
    return splittable(t) ? double(err[std::size_t((t.ay + t.by) / 2) * n + (t.ax + t.bx) / 2]) : 0.0;
  };
  for (auto lv = levels.rbegin(); lv != levels.rend(); ++lv)
    for (const Tri& t : *lv) {
      if (!splittable(t)) continue;
      const int mx = (t.ax + t.bx) / 2, my = (t.ay + t.by) / 2;
      // the triangle's exact error over the samples it covers
      double local = 0;
      {
        const double det = double(t.by - t.ry) * (t.ax - t.rx) + double(t.rx - t.bx) * (t.ay - t.ry);
        const int i0 = std::min({t.ax, t.bx, t.rx}), i1 = std::max({t.ax, t.bx, t.rx});
        const int j0 = std::min({t.ay, t.by, t.ry}), j1 = std::max({t.ay, t.by, t.ry});
        for (int j = j0; j <= j1; ++j)
          for (int i = i0; i <= i1; ++i) {
            const double l1 = (double(t.by - t.ry) * (i - t.rx) + double(t.rx - t.bx) * (j - t.ry)) / det;
            const double l2 = (double(t.ry - t.ay) * (i - t.rx) + double(t.ax - t.rx) * (j - t.ry)) / det;
            const double l3 = 1 - l1 - l2;
            if (l1 < -1e-9 || l2 < -1e-9 || l3 < -1e-9) continue;
            local = std::max(local, std::fabs(l1 * H(t.ax, t.ay) + l2 * H(t.bx, t.by) + l3 * H(t.rx, t.ry) - H(i, j)));
          }
      }
      const double e = std::max({local, mid_err(child1(t)), mid_err(child2(t))});
      float& m = err[std::size_t(my) * n + mx];
      m = std::max(m, float(e));
    }

  // extraction: split while the midpoint's error exceeds the bound
  std::vector<int> index(h.size(), -1);
  auto vertex = [&](int i, int j) {
    int& k = index[std::size_t(j) * n + i];
    if (k < 0) {
      k = int(out.vertices.size());
      out.vertices.push_back({x0 + i * cell, y0 + j * cell, H(i, j)});
    }
    return uint32_t(k);
  };
  std::vector<Tri> stack{{cells, cells, 0, 0, 0, cells}, {0, 0, cells, cells, cells, 0}};
  std::vector<Tri> emitted;
  while (!stack.empty()) {
    const Tri t = stack.back();
    stack.pop_back();
    if (splittable(t) && mid_err(t) > max_error) {
      stack.push_back(child2(t));
      stack.push_back(child1(t));
      continue;
    }
    emitted.push_back(t);
    // counter-clockwise seen from above (+z)
    const long cross = long(t.bx - t.ax) * (t.ry - t.ay) - long(t.by - t.ay) * (t.rx - t.ax);
    const uint32_t a = vertex(t.ax, t.ay), b = vertex(t.bx, t.by), r = vertex(t.rx, t.ry);
    if (cross > 0) out.indices.insert(out.indices.end(), {a, b, r});
    else out.indices.insert(out.indices.end(), {a, r, b});
  }
  out.surface_triangles = out.indices.size() / 3;

  // measured error: every ground sample of the square at the ground's own
  // spacing (finer than `cell` above the leaves) against the mesh
  const double fine = g.flat() ? cell : std::min(cell, g.spacing);
  const int per = std::max(1, int(std::lround(cell / fine)));
  const double step = cell / per;
  for (const Tri& t : emitted) {
    const double ax = t.ax * per, ay = t.ay * per, bx = t.bx * per, by = t.by * per, rx = t.rx * per, ry = t.ry * per;
    const double za = H(t.ax, t.ay), zb = H(t.bx, t.by), zr = H(t.rx, t.ry);
    const double det = (by - ry) * (ax - rx) + (rx - bx) * (ay - ry);
    const int i0 = int(std::min({ax, bx, rx})), i1 = int(std::max({ax, bx, rx}));
    const int j0 = int(std::min({ay, by, ry})), j1 = int(std::max({ay, by, ry}));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double l1 = ((by - ry) * (i - rx) + (rx - bx) * (j - ry)) / det;
        const double l2 = ((ry - ay) * (i - rx) + (ax - rx) * (j - ry)) / det;
        const double l3 = 1 - l1 - l2;
        if (l1 < -1e-9 || l2 < -1e-9 || l3 < -1e-9) continue;
        const double z = l1 * za + l2 * zb + l3 * zr;
        out.max_error = std::max(out.max_error, std::fabs(z - ground_height(g, x0 + i * step, y0 + j * step)));
      }
  }

  // smooth normals: area-weighted face normals of the surface
  out.normals.assign(out.vertices.size(), Vec3{});
  for (std::size_t k = 0; k < out.indices.size(); k += 3) {
    const Vec3& p = out.vertices[out.indices[k]];
    const Vec3& q = out.vertices[out.indices[k + 1]];
    const Vec3& r = out.vertices[out.indices[k + 2]];
    const Vec3 u{q.x - p.x, q.y - p.y, q.z - p.z}, v{r.x - p.x, r.y - p.y, r.z - p.z};
    const Vec3 c{u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
    for (int m = 0; m < 3; ++m) {
      Vec3& nn = out.normals[out.indices[k + m]];
      nn = {nn.x + c.x, nn.y + c.y, nn.z + c.z};
    }
  }
  for (auto& nn : out.normals) {
    const double l = std::sqrt(nn.x * nn.x + nn.y * nn.y + nn.z * nn.z);
    nn = l > 0 ? Vec3{nn.x / l, nn.y / l, nn.z / l} : Vec3{0, 0, 1};
  }

  // skirts: a wall `skirt` metres deep under every border edge, facing out
  out.skirt = skirt;
  const std::size_t surface_indices = out.indices.size();
  for (std::size_t k = 0; k < surface_indices; k += 3)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = out.indices[k + e], b = out.indices[k + (e + 1) % 3];
      const Vec3 pa = out.vertices[a], pb = out.vertices[b];
      auto on = [&](double v, double border) { return std::fabs(v - border) < 1e-6 * size; };
      const bool border = (on(pa.x, x0) && on(pb.x, x0)) || (on(pa.x, x0 + size) && on(pb.x, x0 + size)) ||
                          (on(pa.y, y0) && on(pb.y, y0)) || (on(pa.y, y0 + size) && on(pb.y, y0 + size));
      if (!border) continue;
      // a → b runs counter-clockwise around the tile: outside is on its right
      const uint32_t da = uint32_t(out.vertices.size());
      out.vertices.push_back({pa.x, pa.y, pa.z - skirt});
      out.vertices.push_back({pb.x, pb.y, pb.z - skirt});
      const Vec3 outward{pb.y - pa.y, -(pb.x - pa.x), 0};
      const double l = std::hypot(outward.x, outward.y);
      const Vec3 nrm{outward.x / l, outward.y / l, 0};
      out.normals.push_back(nrm), out.normals.push_back(nrm);
      out.indices.insert(out.indices.end(), {b, a, da, b, da, da + 1});
    }
  return out;
}

}  // namespace merian
