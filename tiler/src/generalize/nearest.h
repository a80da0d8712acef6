// Distances from many points to one set of polygons, for the sampled
// Hausdorff distance (geometric_error.cpp): an R-tree of the polygons' boxes
// visited nearest box first, stopping at the first box farther than the best
// distance found — the distance to the whole set, without measuring every
// polygon of a large cell for every sample.
#pragma once
#include <limits>

#include <boost/geometry/index/rtree.hpp>

#include "bg.h"

namespace merian::bgx {

namespace bgi = boost::geometry::index;
using Box2 = bg::model::box<Pt>;

class PolygonSet {
 public:
  explicit PolygonSet(const Multi& polygons);
  bool empty() const { return polys_.empty(); }
  // 0 inside or on a polygon
  double distance(const Pt& p) const;

 private:
  const Multi& polys_;
  bgi::rtree<std::pair<Box2, std::size_t>, bgi::rstar<16>> tree_;
};

// Largest distance from the boundary of `from`, sampled at its vertices and
// every `step` metres between them, to the set `to` — at least `floor`, and
// returned as soon as it reaches `cap` (callers that take max(floor, min(d,
// cap)) need no more).
double directed_sampled(const Multi& from, const PolygonSet& to, double step, double floor = 0,
                        double cap = std::numeric_limits<double>::infinity());

}  // namespace merian::bgx
