// Two-slope and curved roofs (roofs_internal.h):
//
//   mansard, gambrel   a constant-slope roof (hipped skeleton / gabled) split at
//                      the horizontal line kBreakRun of the way up its run and
//                      lifted piecewise: steep below (kBreakRise of the roof height
//                      over kBreakRun of the run), flat-ish above. Each face is cut
//                      by the plane z = break of the linear roof (a straight chord,
//                      z is affine on a planar face), so every piece stays planar.
//   round              a barrel vault along the ridge over a convex footprint: strips
//                      between lines parallel to the ridge at a half circle's equal
//                      angles, each strip one plane (the chord of the arc).
//   dome, onion        a surface of revolution over a star-shaped footprint: rings
//                      of the outer ring scaled about its centroid (r) at heights
//                      (h) along the profile; trapezoids between rings are planar
//                      (scaled copies of one edge are parallel), triangles to the apex.
//
// Cut points and ring vertices are computed once from the same inputs, so faces
// share them bit-identically (emit_solid checks the solid is closed).
#include <algorithm>
#include <cmath>

#include "geometry2d.h"
#include "roofs_internal.h"

namespace merian::roofs {
namespace {

constexpr double kBreakRun = 0.3;   // the break this far along the run (of the linear roof)...
constexpr double kBreakRise = 0.7;  // ...lifted to this fraction of the roof height

// The cut of p–q (p.z < z < q.z or the reverse) at height z, from the lower end.
Vec3 cut(const Vec3& p, const Vec3& q, double z) {
  const Vec3& lo = p.z < q.z ? p : q;
  const Vec3& hi = p.z < q.z ? q : p;
  const double t = (z - lo.z) / (hi.z - lo.z);
  return {lo.x + t * (hi.x - lo.x), lo.y + t * (hi.y - lo.y), z};
}

}  // namespace

bool roof_two_slope(Solid& s, std::string& why) {
  double eaves = 1e300, top = -1e300;
  for (const auto& f : s.roof) {
    if (!f.holes.empty()) return why = "two-slope roof: face with holes", false;
    for (const auto& v : f.outer) eaves = std::min(eaves, v.z), top = std::max(top, v.z);
  }
  if (!(top - eaves > 1e-3)) return why = "two-slope roof: no rise", false;
  const double zc = eaves + kBreakRun * (top - eaves), zb = eaves + kBreakRise * (top - eaves);
  auto lift = [&](double z) {
    if (z == eaves) return eaves;
    if (z == top) return top;
    if (z == zc) return zb;
    return z < zc ? eaves + (z - eaves) * (zb - eaves) / (zc - eaves) : zb + (z - zc) * (top - zb) / (top - zc);
  };
  std::vector<RoofFace> out;
  for (const auto& f : s.roof) {
    // the ring with its crossings of zc inserted
    std::vector<Vec3> r;
    const std::size_t n = f.outer.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = f.outer[i];
      const Vec3& q = f.outer[(i + 1) % n];
      r.push_back(p);
      if ((p.z < zc && q.z > zc) || (p.z > zc && q.z < zc)) r.push_back(cut(p, q, zc));
    }
    const bool below = std::any_of(r.begin(), r.end(), [&](const Vec3& v) { return v.z < zc; });
    const bool above = std::any_of(r.begin(), r.end(), [&](const Vec3& v) { return v.z > zc; });
    std::vector<std::vector<Vec3>> pieces;
    if (!below || !above) {
      pieces.push_back(r);
    } else {
      std::vector<std::size_t> on;
      for (std::size_t i = 0; i < r.size(); ++i)
        if (r[i].z == zc) on.push_back(i);
      if (on.size() != 2) return why = "two-slope roof: a face crosses the break more than once", false;
      for (int side = 0; side < 2; ++side) {
        std::vector<Vec3> piece;
        const std::size_t from = on[side], to = on[1 - side];
        for (std::size_t i = from;; i = (i + 1) % r.size()) {
          piece.push_back(r[i]);
          if (i == to) break;
        }
        if (piece.size() < 3) return why = "two-slope roof: degenerate piece", false;
        pieces.push_back(std::move(piece));
      }
    }
    for (auto& piece : pieces) {
      for (auto& v : piece) v.z = lift(v.z);
      out.push_back({std::move(piece), {}});
    }
  }
  s.roof = std::move(out);
  return true;
}

bool roof_revolution(const Polygon& p, const std::vector<std::pair<double, double>>& profile, const Building& b_in,
                     const RoofOptions& opt, Solid& s, std::string& why) {
  if (!p.holes.empty()) return why = "revolution roof: footprint with holes", false;
  if (profile.size() < 2 || profile.front() != std::pair<double, double>{1, 0} || profile.back().first != 0)
    return why = "revolution roof: bad profile", false;
  const Vec2 c = geo2::centroid(p.outer);
  const std::size_t n = p.outer.size();
  double run = 0;
  if (!star_shaped_from(p.outer, c, true, run))
    return why = "revolution roof: footprint not star-shaped from its centroid", false;
  Building b = b_in;
  if (!(b.roof.height > 0) && !(b.roof.angle > 0)) b.roof.angle = 45;  // untagged: as high as it is wide
  const Levels l = roof_levels(b, run, opt);
  const double rise = l.top - l.eaves;
  if (!(rise > 1e-3)) return why = "revolution roof: no rise", false;
  const std::size_t k_apex = profile.size() - 1;
  auto point = [&](std::size_t k, std::size_t i) {
    const Vec2& v = p.outer[i % n];
    if (k == 0) return Vec3{v.x, v.y, l.eaves};
    if (k == k_apex) return Vec3{c.x, c.y, l.top};
    const double r = profile[k].first;
    return Vec3{c.x + r * (v.x - c.x), c.y + r * (v.y - c.y), l.eaves + profile[k].second * rise};
  };
  s.footprint = p;
  s.bottom = l.bottom;
  s.roof.clear();
  for (std::size_t k = 0; k < k_apex; ++k)
    for (std::size_t i = 0; i < n; ++i) {
      if (k + 1 == k_apex) s.roof.push_back({{point(k, i), point(k, i + 1), point(k_apex, 0)}, {}});
      else s.roof.push_back({{point(k, i), point(k, i + 1), point(k + 1, i + 1), point(k + 1, i)}, {}});
    }
  return true;
}

bool roof_barrel(const Polygon& p, Vec2 along, const Building& b_in, const RoofOptions& opt, Solid& s, std::string& why) {
  if (!p.holes.empty() || !is_convex(p.outer)) return why = "barrel roof: footprint not convex", false;
  const Vec2 v{-along.y, along.x};  // across the ridge
  auto across_of = [&](const Vec2& q) { return q.x * v.x + q.y * v.y; };
  double lo = 1e300, hi = -1e300;
  for (const auto& q : p.outer) lo = std::min(lo, across_of(q)), hi = std::max(hi, across_of(q));
  const double c = 0.5 * (lo + hi), w = 0.5 * (hi - lo);
  if (!(w > 0.05)) return why = "barrel roof: too narrow", false;
  Building b = b_in;
  if (!(b.roof.height > 0) && !(b.roof.angle > 0)) b.roof.angle = 45;  // untagged: a half circle
  const Levels l = roof_levels(b, w, opt);
  // the lines across the vault: a half circle in kSteps equal angles
  constexpr int kSteps = 12;
  std::vector<double> at(kSteps + 1), z(kSteps + 1);
  for (int j = 0; j <= kSteps; ++j) {
    const double t = j * M_PI / kSteps;
    at[j] = j == 0 ? lo : j == kSteps ? hi : c - w * std::cos(t);
    z[j] = j == 0 || j == kSteps ? l.eaves : j * 2 == kSteps ? l.top : l.eaves + (l.top - l.eaves) * std::sin(t);
  }
  // the ring with every crossing inserted; σ: the across position, exactly at[j] on a line
  struct V {
    Vec2 q;
    double sigma;
    int line;  // j if on line j, else -1
  };
  std::vector<V> ring;
  const std::size_t n = p.outer.size();
  auto classify = [&](const Vec2& q) {
    const double a = across_of(q);
    for (int j = 0; j <= kSteps; ++j)
      if (std::fabs(a - at[j]) < 1e-6) return V{q, at[j], j};
    return V{q, a, -1};
  };
  for (std::size_t i = 0; i < n; ++i) {
    const V va = classify(p.outer[i]), vb = classify(p.outer[(i + 1) % n]);
    ring.push_back(va);
    // crossings strictly between, in order along the edge, from the lower end so both
    // directions of an edge would give the same points
    const V& e0 = va.sigma < vb.sigma ? va : vb;
    const V& e1 = va.sigma < vb.sigma ? vb : va;
    std::vector<V> cuts;
    for (int j = 0; j <= kSteps; ++j) {
      if (!(at[j] > e0.sigma && at[j] < e1.sigma) || j == e0.line || j == e1.line) continue;
      const double t = (at[j] - e0.sigma) / (e1.sigma - e0.sigma);
      cuts.push_back({{e0.q.x + t * (e1.q.x - e0.q.x), e0.q.y + t * (e1.q.y - e0.q.y)}, at[j], j});
    }
    if (va.sigma > vb.sigma) std::reverse(cuts.begin(), cuts.end());
    ring.insert(ring.end(), cuts.begin(), cuts.end());
  }
  auto height = [&](const V& x) {
    if (x.line >= 0) return z[x.line];
    int j = 0;
    while (j + 1 < kSteps && at[j + 1] < x.sigma) ++j;
    return z[j] + (x.sigma - at[j]) / (at[j + 1] - at[j]) * (z[j + 1] - z[j]);
  };
  s.footprint = p;
  s.bottom = l.bottom;
  s.roof.clear();
  for (int j = 0; j < kSteps; ++j) {
    RoofFace f;
    for (const V& x : ring)
      if (x.sigma >= at[j] && x.sigma <= at[j + 1]) f.outer.push_back({x.q.x, x.q.y, height(x)});
    if (f.outer.size() < 3) return why = "barrel roof: empty strip", false;
    s.roof.push_back(std::move(f));
  }
  return true;
}

std::vector<std::pair<double, double>> dome_profile() {
  std::vector<std::pair<double, double>> pr;
  constexpr int k = 12;  // 7.5° steps: 60° (r = 1/2) is a ring
  for (int i = 0; i <= k; ++i) {
    const double t = i * M_PI / 2 / k;
    pr.push_back({i == 0 ? 1.0 : i == k ? 0.0 : std::cos(t), i == 0 ? 0.0 : i == k ? 1.0 : std::sin(t)});
  }
  return pr;
}

std::vector<std::pair<double, double>> onion_profile() {
  // a bulb inside the drum: nearly vertical at the eaves, full at a third of the
  // height, then a concave neck up to a point (r falls, h rises throughout)
  return {{1, 0},      {0.99, 0.08}, {0.96, 0.17}, {0.9, 0.26}, {0.8, 0.36}, {0.66, 0.46}, {0.5, 0.55},
          {0.34, 0.63}, {0.21, 0.71}, {0.12, 0.79}, {0.06, 0.87}, {0.025, 0.94}, {0, 1}};
}

}  // namespace merian::roofs
