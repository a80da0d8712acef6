// Small exact-enough 2D predicates on ENU metres (doubles), shared by repair,
// parts and tests. Orientation tests use plain doubles: footprints are a few
// hundred metres across, far inside double precision.
#pragma once
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <vector>

#include "box_grid.h"
#include "merian/model.h"

namespace merian::geo2 {

inline double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Signed area (shoelace), positive for counter-clockwise.
inline double signed_area(const Ring& r) {
  double a = 0;
  for (std::size_t i = 0, n = r.size(); i < n; ++i) {
    const Vec2& p = r[i];
    const Vec2& q = r[(i + 1) % n];
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

inline Vec2 centroid(const Ring& r) {
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0, n = r.size(); i < n; ++i) {
    const Vec2& p = r[i];
    const Vec2& q = r[(i + 1) % n];
    const double w = p.x * q.y - q.x * p.y;
    a += w, cx += (p.x + q.x) * w, cy += (p.y + q.y) * w;
  }
  if (std::fabs(a) < 1e-12) {
    Vec2 m;
    for (const auto& p : r) m.x += p.x / r.size(), m.y += p.y / r.size();
    return m;
  }
  return {cx / (3 * a), cy / (3 * a)};
}

// Even-odd point in ring.
inline bool inside(const Ring& r, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, n = r.size(), j = n - 1; i < n; j = i++) {
    const Vec2& a = r[i];
    const Vec2& b = r[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

inline bool on_segment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Closed segments ab and cd share a point.
inline bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  if (d1 == 0 && on_segment(c, d, a)) return true;
  if (d2 == 0 && on_segment(c, d, b)) return true;
  if (d3 == 0 && on_segment(a, b, c)) return true;
  if (d4 == 0 && on_segment(a, b, d)) return true;
  return false;
}

inline double point_segment_distance2(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double vx = b.x - a.x, vy = b.y - a.y;
  const double len2 = vx * vx + vy * vy;
  double t = len2 > 0 ? ((p.x - a.x) * vx + (p.y - a.y) * vy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = a.x + t * vx - p.x, dy = a.y + t * vy - p.y;
  return dx * dx + dy * dy;
}

// Segments ab and cd come closer than tol (or cross).
inline bool segments_near(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, double tol) {
  if (segments_intersect(a, b, c, d)) return true;
  const double t2 = tol * tol;
  return point_segment_distance2(a, c, d) <= t2 || point_segment_distance2(b, c, d) <= t2 ||
         point_segment_distance2(c, a, b) <= t2 || point_segment_distance2(d, a, b) <= t2;
}

// The answer of a bounded check: `too_complex` when the work budget of
// box_grid.h ran out first (the caller takes its named fallback).
enum class Meet { no, yes, too_complex };

inline Box segment_box(const Vec2& a, const Vec2& b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::max(a.x, b.x), std::max(a.y, b.y)};
}

// Mean box extent of the rings' segments: the grid cell for them.
inline double mean_segment_extent(std::initializer_list<const Ring*> rings) {
  double sum = 0;
  std::size_t n = 0;
  for (const Ring* r : rings)
    for (std::size_t i = 0; i < r->size(); ++i, ++n) {
      const Box b = segment_box((*r)[i], (*r)[(i + 1) % r->size()]);
      sum += std::max(b.x1 - b.x0, b.y1 - b.y0);
    }
  return n ? sum / n : 1.0;
}

// Below this many segment pairs every pair is tested (no grid to build).
constexpr std::size_t kDirectPairs = 256;

// Two non-adjacent edges of the ring share a point (it is not simple). Adjacent edges
// share their vertex; their overlap (a ~360° turn, a spike) is left to drop_straight.
inline Meet ring_crossing(const Ring& r) {
  const std::size_t n = r.size();
  auto adjacent = [n](std::size_t i, std::size_t j) { return j + 1 == i || (i + 1 == n && j == 0); };  // j < i
  auto test = [&](std::size_t i, std::size_t j) {
    return !adjacent(i, j) && segments_intersect(r[i], r[(i + 1) % n], r[j], r[(j + 1) % n]);
  };
  if (n * n <= 2 * kDirectPairs) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (segment_box(r[i], r[(i + 1) % n]).meets(segment_box(r[j], r[(j + 1) % n])) && test(i, j)) return Meet::yes;
    return Meet::no;
  }
  BoxGrid grid(mean_segment_extent({&r}));
  for (std::size_t i = 0; i < n; ++i) {
    const Box b = segment_box(r[i], r[(i + 1) % n]);
    if (grid.query(b, [&](uint32_t j) { return test(i, j); })) return Meet::yes;
    grid.insert(b, static_cast<uint32_t>(i));
  }
  return grid.over_budget() ? Meet::too_complex : Meet::no;
}

inline bool self_intersects(const Ring& r) { return ring_crossing(r) != Meet::no; }

// Rings closer than `tol` anywhere (or crossing): a hole "touching" its shell through
// lon/lat → ENU rounding is as bad as one sharing an edge exactly (the walls between
// them would be non-manifold or millimetres thick).
inline Meet rings_near(const Ring& p, const Ring& q, double tol) {
  auto test = [&](std::size_t i, std::size_t j) {
    return segments_near(p[i], p[(i + 1) % p.size()], q[j], q[(j + 1) % q.size()], tol);
  };
  if (p.size() * q.size() <= kDirectPairs) {
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = 0; j < q.size(); ++j)
        if (test(i, j)) return Meet::yes;
    return Meet::no;
  }
  BoxGrid grid(mean_segment_extent({&p, &q}) + tol);
  for (std::size_t i = 0; i < p.size(); ++i) grid.insert(segment_box(p[i], p[(i + 1) % p.size()]).padded(tol), static_cast<uint32_t>(i));
  for (std::size_t j = 0; j < q.size(); ++j)
    if (grid.query(segment_box(q[j], q[(j + 1) % q.size()]), [&](uint32_t i) { return test(i, j); })) return Meet::yes;
  return grid.over_budget() ? Meet::too_complex : Meet::no;
}

inline bool rings_touch(const Ring& p, const Ring& q, double tol) { return rings_near(p, q, tol) != Meet::no; }

inline Box ring_box(const Ring& r) {
  Box b{1e300, 1e300, -1e300, -1e300};
  for (const auto& v : r) b.x0 = std::min(b.x0, v.x), b.y0 = std::min(b.y0, v.y), b.x1 = std::max(b.x1, v.x), b.y1 = std::max(b.y1, v.y);
  return b;
}

// Holes kept so far (in `holes`, added in order), found by their boxes: a new
// hole clashes with one it comes within `tol` of, lies in or contains. The
// pairs tested are those whose padded boxes meet, so the answer is the one
// testing every pair gives, at the cost of the near pairs only.
class HoleSet {
 public:
  HoleSet(const std::vector<Ring>& holes, double cell, double tol) : holes_(holes), grid_(cell + tol), tol_(tol) {}
  Meet clashes(const Ring& h) {
    Meet m = Meet::no;
    grid_.query(ring_box(h).padded(tol_), [&](uint32_t k) {
      const Ring& o = holes_[k];
      const Meet t = rings_near(o, h, tol_);
      if (t != Meet::no) return m = t, true;
      if (inside(o, h[0]) || inside(h, o[0])) return m = Meet::yes, true;
      return false;
    });
    return m == Meet::no && grid_.over_budget() ? Meet::too_complex : m;
  }
  // holes_[k] was just added
  void added(std::size_t k) { grid_.insert(ring_box(holes_[k]).padded(tol_), static_cast<uint32_t>(k)); }

 private:
  const std::vector<Ring>& holes_;
  BoxGrid grid_;
  double tol_;
};

// Mean box extent of rings: the grid cell for a HoleSet.
inline double mean_ring_extent(const std::vector<Ring>& rings) {
  double sum = 0;
  for (const auto& r : rings) {
    const Box b = ring_box(r);
    sum += r.empty() ? 0 : std::max(b.x1 - b.x0, b.y1 - b.y0);
  }
  return rings.empty() ? 1.0 : sum / rings.size();
}

// Drops collinear vertices and spikes (the turn at the vertex has |sin| at most
// `collinear_sine`) and vertices after an edge shorter than `min_edge`, until stable
// (removing one can expose the next). Returns whether 3 or more vertices are left.
inline bool drop_straight(Ring& r, double collinear_sine, double min_edge = 0) {
  for (bool changed = true; changed && r.size() >= 3;) {
    changed = false;
    for (std::size_t i = 0; i < r.size() && r.size() >= 3;) {
      const Vec2& a = r[(i + r.size() - 1) % r.size()];
      const Vec2& b = r[i];
      const Vec2& c = r[(i + 1) % r.size()];
      const double la = std::hypot(b.x - a.x, b.y - a.y), lc = std::hypot(c.x - b.x, c.y - b.y);
      if (la < min_edge || std::fabs(cross(a, b, c)) <= collinear_sine * la * lc) {
        r.erase(r.begin() + i);
        changed = true;
      } else {
        ++i;
      }
    }
  }
  return r.size() >= 3;
}

// Andrew's monotone chain; counter-clockwise, no collinear points.
inline Ring convex_hull(Ring pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (pts.size() < 3) return pts;
  Ring h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace merian::geo2
