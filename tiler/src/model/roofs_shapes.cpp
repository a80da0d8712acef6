// Roofs that need no skeleton: flat, skillion (one plane), pyramidal (one
// apex) and gabled on convex footprints (two planes meeting at a ridge,
// which also serves roof:orientation=across and roof:direction).
#include <algorithm>
#include <cmath>

#include "geometry2d.h"
#include "roofs_internal.h"

namespace merian::roofs {
namespace {

std::vector<Vec3> lift(const Ring& r, auto z) {
  std::vector<Vec3> out;
  out.reserve(r.size());
  for (const auto& p : r) out.push_back({p.x, p.y, z(p)});
  return out;
}

}  // namespace

bool is_convex(const Ring& r) {
  for (std::size_t i = 0, n = r.size(); i < n; ++i)
    if (geo2::cross(r[i], r[(i + 1) % n], r[(i + 2) % n]) <= 0) return false;
  return true;
}

Vec2 longest_edge_direction(const Ring& r) {
  Vec2 best{1, 0};
  double len = -1;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const Vec2& a = r[i];
    const Vec2& b = r[(i + 1) % r.size()];
    const double l = std::hypot(b.x - a.x, b.y - a.y);
    if (l > len) len = l, best = {(b.x - a.x) / l, (b.y - a.y) / l};
  }
  return best;
}

Levels roof_levels(const Building& b, double run, const RoofOptions& opt) {
  const double body = std::max(0.0, b.height - b.min_height);
  double rh = b.roof.height > 0 ? b.roof.height
                                : run * std::tan((b.roof.angle > 0 ? std::min(b.roof.angle, 80.0) : opt.default_angle) * M_PI / 180);
  rh = std::min(rh, opt.max_roof_fraction * body);
  Levels l;
  l.bottom = b.min_height * opt.body_height_scale;
  l.eaves = (b.height - rh) * opt.body_height_scale;
  l.top = l.eaves + rh * opt.roof_height_scale;
  return l;
}

void roof_flat(const Polygon& p, double top, std::vector<RoofFace>& out) {
  RoofFace f;
  auto z = [&](const Vec2&) { return top; };
  f.outer = lift(p.outer, z);
  for (const auto& h : p.holes) f.holes.push_back(lift(h, z));
  out.push_back(std::move(f));
}

void roof_skillion(const Polygon& p, Vec2 down, const Building& b, const RoofOptions& opt, Solid& s) {
  double lo = 1e300, hi = -1e300;
  for (const auto& v : p.outer) lo = std::min(lo, v.x * down.x + v.y * down.y), hi = std::max(hi, v.x * down.x + v.y * down.y);
  const Levels l = roof_levels(b, hi - lo, opt);
  s.footprint = p;
  s.bottom = l.bottom;
  const double depth = std::max(hi - lo, 1e-9);
  auto z = [&](const Vec2& v) { return l.top - (l.top - l.eaves) * ((v.x * down.x + v.y * down.y) - lo) / depth; };
  RoofFace f;
  f.outer = lift(p.outer, z);
  for (const auto& h : p.holes) f.holes.push_back(lift(h, z));
  s.roof = {std::move(f)};
}

bool star_shaped_from(const Ring& r, const Vec2& c, bool strict, double& run) {
  run = 0;
  const std::size_t n = r.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = r[i];
    const Vec2& q = r[(i + 1) % n];
    const double len = std::hypot(q.x - a.x, q.y - a.y);
    const double dist = geo2::cross(a, q, c) / len;  // distance of c from the edge's line, > 0 inside
    const double margin = strict ? std::max(0.05 * len, 0.5) : std::min(0.05 * len, 0.5);
    if (dist < margin) return false;
    run = std::max(run, std::sqrt(geo2::point_segment_distance2(c, a, q)));
  }
  return true;
}

bool roof_pyramid(const Polygon& p, const Building& b, const RoofOptions& opt, Solid& s) {
  if (!p.holes.empty()) return false;
  const Vec2 c = geo2::centroid(p.outer);
  const std::size_t n = p.outer.size();
  double run = 0;
  if (!star_shaped_from(p.outer, c, false, run)) return false;
  const Levels l = roof_levels(b, run, opt);
  s.footprint = p;
  s.bottom = l.bottom;
  s.roof.clear();
  const Vec3 apex{c.x, c.y, l.top};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = p.outer[i];
    const Vec2& q = p.outer[(i + 1) % n];
    s.roof.push_back({{{a.x, a.y, l.eaves}, {q.x, q.y, l.eaves}, apex}, {}});
  }
  return true;
}

bool roof_gable_convex(const Polygon& p, Vec2 along, const Building& b, const RoofOptions& opt, Solid& s) {
  if (!p.holes.empty() || !is_convex(p.outer)) return false;
  const Vec2 v{-along.y, along.x};  // across the ridge
  double lo = 1e300, hi = -1e300;
  for (const auto& q : p.outer) lo = std::min(lo, q.x * v.x + q.y * v.y), hi = std::max(hi, q.x * v.x + q.y * v.y);
  const double c = 0.5 * (lo + hi), w = 0.5 * (hi - lo);
  if (!(w > 0.05)) return false;
  const Levels l = roof_levels(b, w, opt);
  auto z = [&](const Vec2& q) { return l.top - (l.top - l.eaves) * std::fabs(q.x * v.x + q.y * v.y - c) / w; };
  // split the ring at the ridge line; a vertex within 1 mm of it is a ridge vertex
  std::vector<Vec3> left, right;  // side d < 0, side d > 0
  std::vector<Vec2> ring;         // the footprint with the ridge crossings inserted
  const std::size_t n = p.outer.size();
  auto d = [&](const Vec2& q) {
    const double x = q.x * v.x + q.y * v.y - c;
    return std::fabs(x) < 1e-3 ? 0.0 : x;
  };
  int crossings = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = p.outer[i];
    const Vec2& q = p.outer[(i + 1) % n];
    const double da = d(a), dq = d(q);
    ring.push_back(a);
    const Vec3 A{a.x, a.y, da == 0 ? l.top : z(a)};
    if (da <= 0) left.push_back(A);
    if (da >= 0) right.push_back(A);
    if (da == 0) ++crossings;
    if ((da < 0 && dq > 0) || (da > 0 && dq < 0)) {
      const double t = da / (da - dq);
      const Vec2 x{a.x + t * (q.x - a.x), a.y + t * (q.y - a.y)};
      ring.push_back(x);
      left.push_back({x.x, x.y, l.top});
      right.push_back({x.x, x.y, l.top});
      ++crossings;
    }
  }
  if (crossings != 2 || left.size() < 3 || right.size() < 3) return false;
  s.footprint = {ring, {}};
  s.bottom = l.bottom;
  s.roof = {{left, {}}, {right, {}}};
  return true;
}

}  // namespace merian::roofs
