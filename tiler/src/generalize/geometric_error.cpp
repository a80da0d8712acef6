// Geometric error of a generalized depiction (docs/tile-format.md
// "Geometric error"): the Hausdorff distance between the depicted footprints
// and the full-detail ones, the largest distance from a point of either set
// to the other (a point inside the other set is at distance 0). Boundaries
// are sampled at their vertices and every `step` metres between them, so the
// value is exact up to step/2.
#include <algorithm>
#include <cmath>
#include <limits>

#include "nearest.h"
#include "merian/pipeline.h"

namespace merian {

namespace bgx {

PolygonSet::PolygonSet(const Multi& polygons) : polys_(polygons) {
  std::vector<std::pair<Box2, std::size_t>> boxes;
  boxes.reserve(polys_.size());
  for (std::size_t i = 0; i < polys_.size(); ++i) boxes.emplace_back(bg::return_envelope<Box2>(polys_[i]), i);
  tree_ = decltype(tree_)(boxes.begin(), boxes.end());  // packed: the same tree for the same polygons
}

double PolygonSet::distance(const Pt& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (auto it = tree_.qbegin(bgi::nearest(p, static_cast<unsigned>(polys_.size()))); it != tree_.qend(); ++it) {
    if (static_cast<double>(bg::distance(p, it->first)) >= best) break;  // no nearer polygon beyond
    best = std::min(best, static_cast<double>(bg::distance(p, polys_[it->second])));
    if (best == 0) break;
  }
  return best;
}

double directed_sampled(const Multi& from, const PolygonSet& to, double step, double floor, double cap) {
  // The distance to a set is 1-Lipschitz: a sample `t` metres along the
  // boundary from one at distance d is at most d + t away, so where that
  // cannot exceed the largest distance found it is not measured (the result
  // is the same; a nanometre margin against rounding).
  double worst = floor;
  auto ring = [&](const Poly::ring_type& r) {
    double last = 0, travelled = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < r.size(); ++i) {
      const double dx = r[i + 1].x() - r[i].x(), dy = r[i + 1].y() - r[i].y();
      const double len = std::hypot(dx, dy);
      const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
      for (int k = 0; k < n; ++k, travelled += len / n) {
        if (last + travelled + 1e-9 <= worst) continue;
        last = to.distance(Pt{r[i].x() + dx * k / n, r[i].y() + dy * k / n});
        travelled = 0;
        worst = std::max(worst, last);
        if (worst >= cap) return;
      }
    }
  };
  for (const auto& q : from) {
    ring(q.outer());
    for (const auto& h : q.inners()) ring(h);
    if (worst >= cap) break;
  }
  return worst;
}

}  // namespace bgx

using namespace bgx;

double directed_hausdorff(const std::vector<Polygon>& from, const std::vector<Polygon>& to, double step) {
  const Multi ma = to_bg(from), mb = to_bg(to);
  if (ma.empty()) return 0;
  if (mb.empty()) return hausdorff_distance(from, to, step);
  return directed_sampled(ma, PolygonSet(mb), std::max(step, 1e-3));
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
  return directed_sampled(mb, PolygonSet(ma), step, directed_sampled(ma, PolygonSet(mb), step));
}

}  // namespace merian
