// Boost.Geometry types for the generalization stage and conversions from
// model.h polygons (outer CCW, holes CW, rings open) to Boost's closed,
// counter-clockwise polygons and back.
#pragma once
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include "merian/model.h"

namespace merian::bgx {

namespace bg = boost::geometry;
using Pt = bg::model::d2::point_xy<double>;
using Poly = bg::model::polygon<Pt, false, true>;  // counter-clockwise, closed
using Multi = bg::model::multi_polygon<Poly>;

inline void to_ring(const Ring& in, Poly::ring_type& out) {
  out.clear();
  for (const auto& v : in) out.emplace_back(v.x, v.y);
  if (!in.empty()) out.emplace_back(in.front().x, in.front().y);
}

inline Multi to_bg(const std::vector<Polygon>& polys) {
  Multi m;
  for (const auto& p : polys) {
    if (p.outer.size() < 3) continue;
    Poly q;
    to_ring(p.outer, q.outer());
    for (const auto& h : p.holes) {
      if (h.size() < 3) continue;
      q.inners().emplace_back();
      to_ring(h, q.inners().back());
    }
    bg::correct(q);
    m.push_back(std::move(q));
  }
  return m;
}

inline Ring from_ring(const Poly::ring_type& r) {
  Ring out;
  for (std::size_t i = 0; i + 1 < r.size(); ++i) out.push_back({r[i].x(), r[i].y()});
  return out;
}

inline std::vector<Polygon> from_bg(const Multi& m) {
  std::vector<Polygon> out;
  for (const auto& q : m) {
    Polygon p;
    p.outer = from_ring(q.outer());
    for (const auto& h : q.inners()) p.holes.push_back(from_ring(h));
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace merian::bgx
