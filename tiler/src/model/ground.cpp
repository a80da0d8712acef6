// Queries of the ground (merian/ground.h): the heightfield is bilinear per
// grid cell, so heights, "is there data" and the extremes under a footprint
// are exact functions of the nodes, the same for every stage that asks.
#include "merian/ground.h"

#include <algorithm>
#include <cmath>

#include "geometry2d.h"

namespace merian {
namespace {

// Grid coordinates of a root-frame point, clamped to the grid (outside it the
// ground continues at its border's height).
struct Cell {
  int i = 0, j = 0;     // lower-left node
  double fu = 0, fv = 0;  // position inside the cell, 0..1
};

Cell locate(const Ground& g, double x, double y) {
  const double u = std::clamp((x - g.x0) / g.spacing, 0.0, double(g.nx - 1));
  const double v = std::clamp((y - g.y0) / g.spacing, 0.0, double(g.ny - 1));
  Cell c;
  c.i = std::min(int(u), std::max(0, g.nx - 2));
  c.j = std::min(int(v), std::max(0, g.ny - 2));
  c.fu = g.nx > 1 ? u - c.i : 0;
  c.fv = g.ny > 1 ? v - c.j : 0;
  return c;
}

double node(const Ground& g, int i, int j) {
  return g.heights[std::size_t(std::min(j, g.ny - 1)) * g.nx + std::min(i, g.nx - 1)];
}

bool in_footprint(const Polygon& p, const Vec2& q) {
  if (!geo2::inside(p.outer, q)) return false;
  for (const auto& h : p.holes)
    if (geo2::inside(h, q)) return false;
  return true;
}

}  // namespace

double ground_height(const Ground& g, double x, double y) {
  if (g.flat()) return g.plane;
  const Cell c = locate(g, x, y);
  const double h00 = node(g, c.i, c.j), h10 = node(g, c.i + 1, c.j);
  const double h01 = node(g, c.i, c.j + 1), h11 = node(g, c.i + 1, c.j + 1);
  return (h00 * (1 - c.fu) + h10 * c.fu) * (1 - c.fv) + (h01 * (1 - c.fu) + h11 * c.fu) * c.fv;
}

bool ground_has_data(const Ground& g, double x, double y) {
  if (g.flat() || g.measured.size() != g.heights.size()) return false;
  const double u = (x - g.x0) / g.spacing, v = (y - g.y0) / g.spacing;
  if (!(u >= 0 && v >= 0 && u <= g.nx - 1 && v <= g.ny - 1)) return false;
  const Cell c = locate(g, x, y);
  auto m = [&](int i, int j) {
    return g.measured[std::size_t(std::min(j, g.ny - 1)) * g.nx + std::min(i, g.nx - 1)] != 0;
  };
  return m(c.i, c.j) && m(c.i + 1, c.j) && m(c.i, c.j + 1) && m(c.i + 1, c.j + 1);
}

GroundRange ground_range(const Ground& g, const std::vector<Polygon>& footprint) {
  GroundRange r{g.plane, g.plane, false};
  if (footprint.empty() || g.flat()) return r;
  bool any = false;
  auto sample = [&](double x, double y) {
    const double h = ground_height(g, x, y);
    if (!any) r.lo = r.hi = h, any = true;
    r.lo = std::min(r.lo, h), r.hi = std::max(r.hi, h);
    r.measured = r.measured || ground_has_data(g, x, y);
  };
  // along every ring edge: pieces between grid-line crossings lie in one
  // cell, where the height is quadratic in the edge parameter
  auto edge = [&](const Vec2& a, const Vec2& b) {
    std::vector<double> ts{0, 1};
    const double ua = (a.x - g.x0) / g.spacing, ub = (b.x - g.x0) / g.spacing;
    const double va = (a.y - g.y0) / g.spacing, vb = (b.y - g.y0) / g.spacing;
    auto crossings = [&](double p, double q, int n) {
      if (p == q) return;
      const double lo = std::max(0.0, std::ceil(std::min(p, q))), hi = std::min(double(n - 1), std::floor(std::max(p, q)));
      for (double k = lo; k <= hi; ++k) ts.push_back((k - p) / (q - p));
    };
    crossings(ua, ub, g.nx);
    crossings(va, vb, g.ny);
    std::sort(ts.begin(), ts.end());
    auto at = [&](double t) { return Vec2{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t}; };
    for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
      const double t0 = ts[k], t1 = ts[k + 1];
      const Vec2 p0 = at(t0), pm = at((t0 + t1) / 2), p1 = at(t1);
      sample(p0.x, p0.y);
      if (t1 - t0 <= 0) continue;
      const double f0 = ground_height(g, p0.x, p0.y), fm = ground_height(g, pm.x, pm.y), f1 = ground_height(g, p1.x, p1.y);
      const double qa = 2 * (f0 + f1 - 2 * fm), qb = 4 * fm - 3 * f0 - f1;
      if (std::fabs(qa) > 1e-12) {
        const double s = -qb / (2 * qa);
        if (s > 0 && s < 1) {
          const Vec2 ps = at(t0 + (t1 - t0) * s);
          sample(ps.x, ps.y);
        }
      }
    }
    sample(b.x, b.y);
  };
  for (const Polygon& p : footprint) {
    auto ring = [&](const Ring& rg) {
      for (std::size_t k = 0; k < rg.size(); ++k) edge(rg[k], rg[(k + 1) % rg.size()]);
    };
    ring(p.outer);
    for (const auto& h : p.holes) ring(h);
    // grid nodes inside the polygon
    double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
    for (const auto& v : p.outer) xlo = std::min(xlo, v.x), xhi = std::max(xhi, v.x), ylo = std::min(ylo, v.y), yhi = std::max(yhi, v.y);
    const int i0 = std::max(0, int(std::ceil((xlo - g.x0) / g.spacing)));
    const int i1 = std::min(g.nx - 1, int(std::floor((xhi - g.x0) / g.spacing)));
    const int j0 = std::max(0, int(std::ceil((ylo - g.y0) / g.spacing)));
    const int j1 = std::min(g.ny - 1, int(std::floor((yhi - g.y0) / g.spacing)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Vec2 q{g.x0 + i * g.spacing, g.y0 + j * g.spacing};
        if (in_footprint(p, q)) sample(q.x, q.y);
      }
  }
  return r;
}

}  // namespace merian
