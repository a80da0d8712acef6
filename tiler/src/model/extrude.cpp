// LoD1 extrusion: a closed, watertight prism per footprint polygon — one quad
// (two triangles) per ring edge, a top cap and a bottom cap that reuse the
// ring vertices exactly (no Steiner points), so every edge is shared by two
// triangles once positions are welded. Flat normals: each face has its own
// vertices. Output is appended in the glTF frame (x east, y up, z south)
// relative to `origin` (docs/tile-format.md "Frames").
#include <cmath>

#include "merian/pipeline.h"

namespace merian {
namespace {

struct Out {
  Mesh& m;
  Vec3 o;
  uint32_t fid;
  Surface surface = Surface::wall;
  uint32_t vertex(double x, double y, double z, double nx, double ny, double nz) {
    const auto i = static_cast<uint32_t>(m.feature_ids.size());
    m.positions.insert(m.positions.end(), {static_cast<float>(x - o.x), static_cast<float>(z - o.z),
                                           static_cast<float>(-(y - o.y))});
    m.normals.insert(m.normals.end(), {static_cast<float>(nx), static_cast<float>(nz), static_cast<float>(-ny)});
    m.feature_ids.push_back(fid);
    m.surfaces.push_back(static_cast<uint8_t>(surface));
    return i;
  }
};

}  // namespace

bool extrude_lod1(const Building& b, const Vec3& origin, uint32_t feature_id, Mesh& mesh,
                  std::vector<uint32_t>& tris) {
  const std::size_t v0 = mesh.vertex_count(), i0 = mesh.indices.size();
  if (mesh.surfaces.size() != v0) mesh.surfaces.assign(v0, static_cast<uint8_t>(Surface::wall));
  Out out{mesh, origin, feature_id};
  const double top = b.height, bottom = b.min_height;
  for (const Polygon& poly : b.footprint) {
    tris.clear();
    std::size_t n = poly.outer.size();
    for (const auto& h : poly.holes) n += h.size();
    if (!triangulate_polygon(poly, tris) || tris.size() != 3 * (n + 2 * poly.holes.size() - 2)) {
      mesh.positions.resize(3 * v0), mesh.normals.resize(3 * v0), mesh.feature_ids.resize(v0);
      mesh.surfaces.resize(v0), mesh.indices.resize(i0);
      return false;
    }
    // caps
    for (int cap = 0; cap < 2; ++cap) {
      const double z = cap == 0 ? top : bottom;
      const double nz = cap == 0 ? 1.0 : -1.0;
      const uint32_t base = static_cast<uint32_t>(mesh.vertex_count());
      out.surface = cap == 0 ? Surface::roof : Surface::ground;
      auto ring_vertices = [&](const Ring& r) {
        for (const auto& p : r) out.vertex(p.x, p.y, z, 0, 0, nz);
      };
      ring_vertices(poly.outer);
      for (const auto& h : poly.holes) ring_vertices(h);
      for (std::size_t t = 0; t < tris.size(); t += 3) {
        if (cap == 0) mesh.indices.insert(mesh.indices.end(), {base + tris[t], base + tris[t + 1], base + tris[t + 2]});
        else mesh.indices.insert(mesh.indices.end(), {base + tris[t], base + tris[t + 2], base + tris[t + 1]});
      }
    }
    out.surface = Surface::wall;
    // walls: outer CCW and holes CW, so (dy, -dx) points out of the solid
    auto walls = [&](const Ring& r) {
      for (std::size_t i = 0; i < r.size(); ++i) {
        const Vec2& a = r[i];
        const Vec2& c = r[(i + 1) % r.size()];
        const double dx = c.x - a.x, dy = c.y - a.y, len = std::hypot(dx, dy);
        const double nx = dy / len, ny = -dx / len;
        const uint32_t q = out.vertex(a.x, a.y, bottom, nx, ny, 0);
        out.vertex(c.x, c.y, bottom, nx, ny, 0);
        out.vertex(c.x, c.y, top, nx, ny, 0);
        out.vertex(a.x, a.y, top, nx, ny, 0);
        mesh.indices.insert(mesh.indices.end(), {q, q + 1, q + 2, q, q + 2, q + 3});
      }
    };
    walls(poly.outer);
    for (const auto& h : poly.holes) walls(h);
  }
  return true;
}

}  // namespace merian
