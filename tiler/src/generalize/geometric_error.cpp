// Geometric error of a generalized depiction (docs/tile-format.md
// "Geometric error"): the Hausdorff distance between the depicted footprints
// and the full-detail ones, the largest distance from a point of either set
// to the other (a point inside the other set is at distance 0). Boundaries
// are sampled at their vertices and every `step` metres between them, so the
// value is exact up to step/2.
#include <cmath>

#include "bg.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

using namespace bgx;

// Largest distance from the boundary samples of `from` to the set `to`.
double directed(const Multi& from, const Multi& to, double step) {
  double worst = 0;
  auto ring = [&](const Poly::ring_type& r) {
    for (std::size_t i = 0; i + 1 < r.size(); ++i) {
      const double dx = r[i + 1].x() - r[i].x(), dy = r[i + 1].y() - r[i].y();
      const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(dx, dy) / step)));
      for (int k = 0; k < n; ++k) {
        const Pt p{r[i].x() + dx * k / n, r[i].y() + dy * k / n};
        worst = std::max(worst, static_cast<double>(bg::distance(p, to)));
      }
    }
  };
  for (const auto& q : from) {
    ring(q.outer());
    for (const auto& h : q.inners()) ring(h);
  }
  return worst;
}

}  // namespace

double directed_hausdorff(const std::vector<Polygon>& from, const std::vector<Polygon>& to, double step) {
  const Multi ma = to_bg(from), mb = to_bg(to);
  if (ma.empty()) return 0;
  if (mb.empty()) return hausdorff_distance(from, to, step);
  return directed(ma, mb, std::max(step, 1e-3));
}

double hausdorff_distance(const std::vector<Polygon>& a, const std::vector<Polygon>& b, double step) {
  const Multi ma = to_bg(a), mb = to_bg(b);
  if (ma.empty() && mb.empty()) return 0;
  if (ma.empty() || mb.empty()) {
    // against nothing: the largest distance of the set from its own centre
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& p : a.empty() ? b : a)
      for (const auto& v : p.outer) x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    return 0.5 * std::hypot(x1 - x0, y1 - y0);
  }
  step = std::max(step, 1e-3);
  return std::max(directed(ma, mb, step), directed(mb, ma, step));
}

}  // namespace merian
