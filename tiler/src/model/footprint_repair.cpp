// Footprint normalisation (pipeline.h stage 3, repair_footprint). Per ring: close it, merge
// vertices closer than `snap` (duplicates), drop collinear vertices and
// spikes, drop zero-area rings; then orient outers CCW and holes CW (what
// CGAL's straight skeleton needs later), give each hole to the outer that
// contains it, and check simplicity: a self-intersecting outer becomes its
// convex hull (a documented, visible fallback; a full arrangement-based repair
// needs CGAL ≥ 6's Polygon_repair), a hole that touches or crosses its shell
// or another hole is dropped. Every step taken is named in `fallbacks`.
#include <algorithm>

#include "geometry2d.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

using namespace geo2;

void note(std::vector<std::string>& fallbacks, const char* reason) {
  if (std::find(fallbacks.begin(), fallbacks.end(), reason) == fallbacks.end()) fallbacks.emplace_back(reason);
}

// Cleans one ring in place; returns false if nothing with area is left.
bool clean_ring(Ring& r, const RepairOptions& opt, std::vector<std::string>& fallbacks) {
  r.erase(std::remove_if(r.begin(), r.end(), [](const Vec2& p) { return !std::isfinite(p.x) || !std::isfinite(p.y); }),
          r.end());
  if (r.size() >= 2 && r.front().x == r.back().x && r.front().y == r.back().y) {
    r.pop_back();
  } else if (r.size() >= 3) {
    note(fallbacks, "unclosed_ring");
  }
  const double snap2 = opt.snap * opt.snap;
  auto near = [&](const Vec2& a, const Vec2& b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) <= snap2; };
  std::size_t out = 0;
  bool dup = false;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (out > 0 && near(r[out - 1], r[i])) { dup = true; continue; }
    r[out++] = r[i];
  }
  r.resize(out);
  while (r.size() > 1 && near(r.front(), r.back())) r.pop_back(), dup = true;
  if (dup) note(fallbacks, "duplicate_vertices");
  // Collinear vertices and spikes: the turn at the vertex has |sin| below the
  // threshold.
  drop_straight(r, opt.collinear_sine);
  // A figure-eight can have zero signed area and still cover ground: the
  // caller's self-intersection test turns it into its hull.
  if (r.size() < 3 || (std::fabs(signed_area(r)) < opt.min_area &&
                       !(self_intersects(r) && std::fabs(signed_area(convex_hull(r))) >= opt.min_area))) {
    note(fallbacks, "zero_area_ring");
    return false;
  }
  return true;
}

}  // namespace

std::vector<Polygon> repair_footprint(const std::vector<Ring>& outers_in, const std::vector<Ring>& inners_in,
                                      const RepairOptions& opt, std::vector<std::string>& fallbacks) {
  std::vector<Polygon> polys;
  for (Ring r : outers_in) {
    if (!clean_ring(r, opt, fallbacks)) continue;
    if (signed_area(r) < 0) std::reverse(r.begin(), r.end());
    if (const Meet m = ring_crossing(r); m != Meet::no) {
      note(fallbacks, m == Meet::yes ? "self_intersection_convex_hull" : "footprint_too_complex");
      r = convex_hull(r);
      if (r.size() < 3 || signed_area(r) < opt.min_area) continue;
    }
    polys.push_back({std::move(r), {}});
  }
  // holes are found by their boxes (geometry2d.h HoleSet), so 10,000 holes
  // cost about 10,000 tests, not 5 × 10^7
  const double cell = mean_ring_extent(inners_in);
  std::vector<HoleSet> kept;
  for (const auto& p : polys) kept.emplace_back(p.holes, cell, 2 * opt.snap);
  for (Ring h : inners_in) {
    if (!clean_ring(h, opt, fallbacks)) continue;
    if (signed_area(h) > 0) std::reverse(h.begin(), h.end());
    std::size_t owner = polys.size();
    for (std::size_t k = 0; k < polys.size() && owner == polys.size(); ++k)
      if (inside(polys[k].outer, h[0])) owner = k;
    if (owner == polys.size()) { note(fallbacks, "hole_outside_shell_dropped"); continue; }
    Meet m = ring_crossing(h);
    if (m == Meet::no) m = rings_near(polys[owner].outer, h, 2 * opt.snap);
    if (m != Meet::no) { note(fallbacks, m == Meet::yes ? "hole_touching_shell_dropped" : "footprint_too_complex"); continue; }
    m = kept[owner].clashes(h);
    if (m != Meet::no) { note(fallbacks, m == Meet::yes ? "hole_overlapping_hole_dropped" : "footprint_too_complex"); continue; }
    polys[owner].holes.push_back(std::move(h));
    kept[owner].added(polys[owner].holes.size() - 1);
  }
  return polys;
}

}  // namespace merian
