// Footprint normalisation (DESIGN.md "repair"). Per ring: close it, merge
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

bool self_intersects(const Ring& r) {
  const std::size_t n = r.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = r[i];
    const Vec2& b = r[(i + 1) % n];
    const double x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x), y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
      const Vec2& c = r[j];
      const Vec2& d = r[(j + 1) % n];
      if (std::max(c.x, d.x) < x0 || std::min(c.x, d.x) > x1 || std::max(c.y, d.y) < y0 || std::min(c.y, d.y) > y1)
        continue;
      if (segments_intersect(a, b, c, d)) return true;
    }
    // adjacent segments overlapping (a turn of ~360°) is caught by the spike
    // removal in clean_ring.
  }
  return false;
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
  // threshold. Repeat until stable (removing one can expose the next).
  for (bool changed = true; changed && r.size() >= 3;) {
    changed = false;
    for (std::size_t i = 0; i < r.size() && r.size() >= 3;) {
      const Vec2& a = r[(i + r.size() - 1) % r.size()];
      const Vec2& b = r[i];
      const Vec2& c = r[(i + 1) % r.size()];
      const double la = std::hypot(b.x - a.x, b.y - a.y), lc = std::hypot(c.x - b.x, c.y - b.y);
      if (std::fabs(cross(a, b, c)) <= opt.collinear_sine * la * lc) {
        r.erase(r.begin() + i);
        changed = true;
      } else {
        ++i;
      }
    }
  }
  // A figure-eight can have zero signed area and still cover ground: the
  // caller's self-intersection test turns it into its hull.
  if (r.size() < 3 || (std::fabs(signed_area(r)) < opt.min_area &&
                       !(self_intersects(r) && std::fabs(signed_area(convex_hull(r))) >= opt.min_area))) {
    note(fallbacks, "zero_area_ring");
    return false;
  }
  return true;
}

// Rings closer than `tol` anywhere: a hole "touching" its shell through
// lon/lat → ENU rounding is as bad as one sharing an edge exactly (the walls
// between them would be non-manifold or millimetres thick).
bool rings_touch(const Ring& p, const Ring& q, double tol) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < q.size(); ++j)
      if (segments_near(p[i], p[(i + 1) % p.size()], q[j], q[(j + 1) % q.size()], tol)) return true;
  return false;
}

}  // namespace

std::vector<Polygon> repair_footprint(const std::vector<Ring>& outers_in, const std::vector<Ring>& inners_in,
                                      const RepairOptions& opt, std::vector<std::string>& fallbacks) {
  std::vector<Polygon> polys;
  for (Ring r : outers_in) {
    if (!clean_ring(r, opt, fallbacks)) continue;
    if (signed_area(r) < 0) std::reverse(r.begin(), r.end());
    if (self_intersects(r)) {
      note(fallbacks, "self_intersection_convex_hull");
      r = convex_hull(r);
      if (r.size() < 3 || signed_area(r) < opt.min_area) continue;
    }
    polys.push_back({std::move(r), {}});
  }
  for (Ring h : inners_in) {
    if (!clean_ring(h, opt, fallbacks)) continue;
    if (signed_area(h) > 0) std::reverse(h.begin(), h.end());
    Polygon* owner = nullptr;
    for (auto& p : polys)
      if (inside(p.outer, h[0])) { owner = &p; break; }
    if (!owner) { note(fallbacks, "hole_outside_shell_dropped"); continue; }
    if (self_intersects(h) || rings_touch(owner->outer, h, 2 * opt.snap)) { note(fallbacks, "hole_touching_shell_dropped"); continue; }
    bool clash = false;
    for (const auto& o : owner->holes) clash = clash || rings_touch(o, h, 2 * opt.snap) || inside(o, h[0]) || inside(h, o[0]);
    if (clash) { note(fallbacks, "hole_overlapping_hole_dropped"); continue; }
    owner->holes.push_back(std::move(h));
  }
  return polys;
}

}  // namespace merian
