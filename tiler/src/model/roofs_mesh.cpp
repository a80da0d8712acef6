// Building solid assembly: walls are cut to the roof's boundary so that walls
// and roof share every vertex (no T-junctions), the ground cap closes the
// bottom, and the result is checked to be a closed, consistently oriented
// 2-manifold after the float conversion the tile uses (the shadow volumes
// need closed casters). Wall tops follow the roof: along each footprint edge
// the roof boundary is a chain from the edge's start to its end (eaves, gable
// rakes, skillion slopes); the wall is the polygon under that chain.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <tuple>

#include "geometry2d.h"
#include "roofs_internal.h"

namespace merian::roofs {
namespace {

struct Emit {
  Mesh& m;
  Vec3 o;
  uint32_t fid;
  uint32_t vertex(const Vec3& p, const Vec3& n, Surface s) {
    const auto i = static_cast<uint32_t>(m.feature_ids.size());
    m.positions.insert(m.positions.end(), {static_cast<float>(p.x - o.x), static_cast<float>(p.z - o.z),
                                           static_cast<float>(-(p.y - o.y))});
    m.normals.insert(m.normals.end(), {static_cast<float>(n.x), static_cast<float>(n.z), static_cast<float>(-n.y)});
    m.feature_ids.push_back(fid);
    m.surfaces.push_back(static_cast<uint8_t>(s));
    return i;
  }
};

Vec3 newell(const std::vector<Vec3>& r) {
  Vec3 n;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Vec3& a = r[i];
    const Vec3& b = r[(i + 1) % r.size()];
    n.x += (a.y - b.y) * (a.z + b.z);
    n.y += (a.z - b.z) * (a.x + b.x);
    n.z += (a.x - b.x) * (a.y + b.y);
  }
  const double l = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  if (l > 0) n = {n.x / l, n.y / l, n.z / l};
  return n;
}

using Key = std::tuple<double, double, double>;
Key key(const Vec3& p) { return {p.x, p.y, p.z}; }

struct BoundaryEdge {
  Vec3 a, b;
  double ta = 0, tb = 0;
};

}  // namespace

bool emit_solid(const Solid& s, const Vec3& origin, uint32_t fid, Mesh& mesh, std::string& why) {
  const std::size_t v0 = mesh.vertex_count(), i0 = mesh.indices.size();
  const bool had_surfaces = mesh.surfaces.size() == v0;
  if (!had_surfaces) mesh.surfaces.assign(v0, static_cast<uint8_t>(Surface::wall));
  auto fail = [&](std::string w) {
    mesh.positions.resize(3 * v0), mesh.normals.resize(3 * v0), mesh.feature_ids.resize(v0);
    mesh.surfaces.resize(v0), mesh.indices.resize(i0);
    why = std::move(w);
    return false;
  };
  Emit out{mesh, origin, fid};
  std::vector<uint32_t> tris;

  // ---- roof faces, and the directed edges of their rings
  std::map<std::pair<Key, Key>, int> directed;
  for (const RoofFace& f : s.roof) {
    const Vec3 n = newell(f.outer);
    if (!(n.z > 1e-6)) return fail("vertical or degenerate roof face");
    std::vector<Vec3> pts = f.outer;
    for (const auto& h : f.holes) pts.insert(pts.end(), h.begin(), h.end());
    tris.clear();
    if (f.holes.empty() && f.outer.size() == 3) {
      tris = {0, 1, 2};
    } else {
      Polygon xy;
      for (const auto& p : f.outer) xy.outer.push_back({p.x, p.y});
      for (const auto& h : f.holes) {
        xy.holes.emplace_back();
        for (const auto& p : h) xy.holes.back().push_back({p.x, p.y});
      }
      if (!triangulate_polygon(xy, tris) || tris.size() != 3 * (pts.size() + 2 * f.holes.size() - 2))
        return fail("roof face triangulation");
    }
    const uint32_t base = static_cast<uint32_t>(mesh.vertex_count());
    for (const auto& p : pts) out.vertex(p, n, Surface::roof);
    for (std::size_t t = 0; t < tris.size(); t += 3) {
      const Vec3 &a = pts[tris[t]], &b = pts[tris[t + 1]], &c = pts[tris[t + 2]];
      // a non-planar face (a moved gable node) must still face up everywhere
      if ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) <= 0) return fail("roof triangle facing down");
      mesh.indices.insert(mesh.indices.end(), {base + tris[t], base + tris[t + 1], base + tris[t + 2]});
    }
    auto ring_edges = [&](const std::vector<Vec3>& r) {
      for (std::size_t i = 0; i < r.size(); ++i) ++directed[{key(r[i]), key(r[(i + 1) % r.size()])}];
    };
    ring_edges(f.outer);
    for (const auto& h : f.holes) ring_edges(h);
  }

  // ---- roof boundary (edges without a twin), assigned to footprint edges
  std::vector<BoundaryEdge> boundary;
  for (const auto& [e, n] : directed) {
    if (n != 1) return fail("roof edge used twice in one direction");
    if (directed.count({e.second, e.first})) continue;
    boundary.push_back({{std::get<0>(e.first), std::get<1>(e.first), std::get<2>(e.first)},
                        {std::get<0>(e.second), std::get<1>(e.second), std::get<2>(e.second)}});
  }
  std::vector<const Ring*> rings{&s.footprint.outer};
  for (const auto& h : s.footprint.holes) rings.push_back(&h);
  std::vector<std::vector<std::vector<BoundaryEdge>>> chains(rings.size());
  for (std::size_t r = 0; r < rings.size(); ++r) chains[r].resize(rings[r]->size());
  // the first footprint edge (by ring, then index) that holds both ends
  auto place = [&](std::size_t r, std::size_t i, const BoundaryEdge& be) {
    const Ring& ring = *rings[r];
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    const double dx = b.x - a.x, dy = b.y - a.y, L2 = dx * dx + dy * dy, L = std::sqrt(L2);
    auto on = [&](const Vec3& p, double& t) {
      t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / L2;
      const double d = std::fabs((p.x - a.x) * dy - (p.y - a.y) * dx) / L;
      return d <= 1e-6 * (1 + L) && t >= -1e-9 && t <= 1 + 1e-9;
    };
    BoundaryEdge e = be;
    if (!(on(be.a, e.ta) && on(be.b, e.tb) && e.tb > e.ta)) return false;
    chains[r][i].push_back(e);
    return true;
  };
  std::vector<std::pair<uint32_t, uint32_t>> edge_of;  // grid id → (ring, index)
  for (std::size_t r = 0; r < rings.size(); ++r)
    for (std::size_t i = 0; i < rings[r]->size(); ++i) edge_of.push_back({static_cast<uint32_t>(r), static_cast<uint32_t>(i)});
  if (boundary.size() * edge_of.size() <= geo2::kDirectPairs * 16) {
    for (const BoundaryEdge& be : boundary) {
      bool placed = false;
      for (std::size_t r = 0; r < rings.size() && !placed; ++r)
        for (std::size_t i = 0; i < rings[r]->size() && !placed; ++i) placed = place(r, i, be);
      if (!placed) return fail("roof boundary edge off the footprint");
    }
  } else {
    // a 100,000-vertex footprint: footprint edges by box (geo2::BoxGrid),
    // the same first match as the scan above at the cost of the near edges
    double extent = 0;
    for (const Ring* ring : rings) extent += geo2::mean_segment_extent({ring}) * ring->size();
    geo2::BoxGrid grid(extent / std::max<std::size_t>(1, edge_of.size()));
    for (uint32_t k = 0; k < edge_of.size(); ++k) {
      const Ring& ring = *rings[edge_of[k].first];
      const Vec2& a = ring[edge_of[k].second];
      const Vec2& b = ring[(edge_of[k].second + 1) % ring.size()];
      const double L = std::hypot(b.x - a.x, b.y - a.y);
      grid.insert(geo2::segment_box(a, b).padded(2e-6 * (1 + L)), k);
    }
    std::vector<uint32_t> cand;
    for (const BoundaryEdge& be : boundary) {
      cand.clear();
      grid.query({be.a.x, be.a.y, be.a.x, be.a.y}, [&](uint32_t k) { return cand.push_back(k), false; });
      if (grid.over_budget()) return fail("roof boundary too complex to place");
      std::sort(cand.begin(), cand.end());  // grid ids follow (ring, index) order
      bool placed = false;
      for (std::size_t c = 0; c < cand.size() && !placed; ++c) placed = place(edge_of[cand[c]].first, edge_of[cand[c]].second, be);
      if (!placed) return fail("roof boundary edge off the footprint");
    }
  }

  // ---- walls: the polygon under each chain, in the wall's (s, z) plane
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const Ring& ring = *rings[r];
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2& a = ring[i];
      const Vec2& b = ring[(i + 1) % ring.size()];
      auto& ch = chains[r][i];
      std::sort(ch.begin(), ch.end(), [](const BoundaryEdge& x, const BoundaryEdge& y) { return x.ta < y.ta; });
      if (ch.empty() || ch.front().a.x != a.x || ch.front().a.y != a.y || ch.back().b.x != b.x || ch.back().b.y != b.y)
        return fail("roof does not reach a wall's corners");
      std::vector<Vec3> top{ch.front().a};
      for (std::size_t k = 0; k < ch.size(); ++k) {
        if (k > 0 && key(ch[k].a) != key(ch[k - 1].b)) return fail("roof boundary gap along a wall");
        top.push_back(ch[k].b);
      }
      for (const auto& p : top)
        if (!(p.z > s.bottom + 1e-3)) return fail("roof below the building's bottom");
      const double dx = b.x - a.x, dy = b.y - a.y, L = std::hypot(dx, dy);
      const Vec3 n{dy / L, -dx / L, 0};
      const uint32_t base = static_cast<uint32_t>(mesh.vertex_count());
      out.vertex({a.x, a.y, s.bottom}, n, Surface::wall);
      out.vertex({b.x, b.y, s.bottom}, n, Surface::wall);
      for (std::size_t k = top.size(); k-- > 0;) out.vertex(top[k], n, Surface::wall);
      if (top.size() == 2) {
        mesh.indices.insert(mesh.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        continue;
      }
      Polygon sz;
      sz.outer = {{0, s.bottom}, {L, s.bottom}};
      for (std::size_t k = top.size(); k-- > 0;)
        sz.outer.push_back({((top[k].x - a.x) * dx + (top[k].y - a.y) * dy) / L, top[k].z});
      tris.clear();
      if (!triangulate_polygon(sz, tris) || tris.size() != 3 * (sz.outer.size() - 2)) return fail("wall triangulation");
      for (uint32_t t : tris) mesh.indices.push_back(base + t);
    }
  }

  // ---- ground
  tris.clear();
  std::size_t n = s.footprint.outer.size();
  for (const auto& h : s.footprint.holes) n += h.size();
  if (!triangulate_polygon(s.footprint, tris) || tris.size() != 3 * (n + 2 * s.footprint.holes.size() - 2))
    return fail("ground triangulation");
  {
    const uint32_t base = static_cast<uint32_t>(mesh.vertex_count());
    for (const Ring* r : rings)
      for (const auto& p : *r) out.vertex({p.x, p.y, s.bottom}, {0, 0, -1}, Surface::ground);
    for (std::size_t t = 0; t < tris.size(); t += 3)
      mesh.indices.insert(mesh.indices.end(), {base + tris[t], base + tris[t + 2], base + tris[t + 1]});
  }

  // ---- closed 2-manifold in float, no degenerate triangles
  std::map<std::array<float, 3>, uint32_t> weld;
  auto wid = [&](uint32_t v) {
    std::array<float, 3> k{mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]};
    return weld.emplace(k, static_cast<uint32_t>(weld.size())).first->second;
  };
  std::map<std::pair<uint32_t, uint32_t>, int> half;
  for (std::size_t t = i0; t < mesh.indices.size(); t += 3) {
    uint32_t w[3];
    for (int k = 0; k < 3; ++k) w[k] = wid(mesh.indices[t + k]);
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) return fail("degenerate triangle after float conversion");
    for (int k = 0; k < 3; ++k)
      if (++half[{w[k], w[(k + 1) % 3]}] > 1) return fail("edge used twice in one direction");
  }
  for (const auto& [e, c] : half)
    if (!half.count({e.second, e.first})) return fail("open edge");
  if (!had_surfaces && v0 > 0) {
    // the mesh had no surface tags before: keep "unknown" consistent (empty)
  }
  return true;
}

}  // namespace merian::roofs
