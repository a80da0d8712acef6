// Cells for cell-based generalization (Glander & Döllner 2009: "cells are
// the blocks enclosed by the street network"). The street network's
// segments go into a planar arrangement (CGAL Arrangement_2 with exact
// constructions, so crossing streets split each other exactly); its bounded
// faces are the cells, and each building belongs to the face holding its
// footprint centroid (a building across a cell border goes wholly to one
// cell). Dangling streets (dead ends, streets that do not close a cell) are
// antennae inside a face and split nothing. Buildings with no bounded face
// around them, or in a face larger than max_cell_area (a park, the sea, an
// extract with no streets), take the documented fallback: a grid square of
// their level (cell_key). CGAL lives in this TU alone (slow to compile).
#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include <CGAL/Arr_batched_point_location.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include "merian/pipeline.h"

namespace merian {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Traits = CGAL::Arr_segment_traits_2<K>;
using Arr = CGAL::Arrangement_2<Traits>;
using P2 = K::Point_2;

// Street nodes snapped to a centimetre, so that ways sharing a node share it
// exactly and repeated segments collapse.
double snap(double v) { return std::round(v * 100.0) / 100.0; }

double ccb_area(Arr::Ccb_halfedge_const_circulator c) {
  double a = 0;
  auto e = c;
  do {
    const double x0 = CGAL::to_double(e->source()->point().x()), y0 = CGAL::to_double(e->source()->point().y());
    const double x1 = CGAL::to_double(e->target()->point().x()), y1 = CGAL::to_double(e->target()->point().y());
    a += x0 * y1 - x1 * y0;
  } while (++e != c);
  return 0.5 * a;
}

}  // namespace

CellMap locate_cells(const std::vector<Line>& lines, const std::vector<Building>& bs, const CellOptions& opt) {
  CellMap out;
  out.cell_of.assign(bs.size(), -1);
  std::vector<std::array<double, 4>> segs;
  for (const auto& l : lines)
    for (std::size_t i = 0; i + 1 < l.points.size(); ++i) {
      std::array<double, 4> s{snap(l.points[i].x), snap(l.points[i].y), snap(l.points[i + 1].x), snap(l.points[i + 1].y)};
      if (s[0] == s[2] && s[1] == s[3]) continue;
      if (std::make_pair(s[0], s[1]) > std::make_pair(s[2], s[3])) std::swap(s[0], s[2]), std::swap(s[1], s[3]);
      if (std::isfinite(s[0]) && std::isfinite(s[1]) && std::isfinite(s[2]) && std::isfinite(s[3])) segs.push_back(s);
    }
  std::sort(segs.begin(), segs.end());
  segs.erase(std::unique(segs.begin(), segs.end()), segs.end());
  out.segments = segs.size();
  // the located points: every building's centroid (with geometry), grouped by position
  std::map<std::pair<double, double>, std::vector<uint32_t>> at;
  for (uint32_t i = 0; i < bs.size(); ++i)
    if (!bs[i].footprint.empty()) at[{bs[i].centroid.x, bs[i].centroid.y}].push_back(i);
  if (segs.empty()) {
    for (const auto& [p, ids] : at) out.outside += ids.size();
    return out;
  }
  std::vector<Traits::X_monotone_curve_2> curves;
  curves.reserve(segs.size());
  for (const auto& s : segs) curves.emplace_back(P2(s[0], s[1]), P2(s[2], s[3]));
  Arr arr;
  CGAL::insert(arr, curves.begin(), curves.end());  // one sweep for all segments

  // face ids in the arrangement's own (deterministic) order; -1 for huge faces
  std::unordered_map<const void*, int32_t> face_id;
  int32_t next = 0;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    if (f->is_unbounded()) continue;
    const double area = std::fabs(ccb_area(f->outer_ccb()));
    face_id[&*f] = area > opt.max_cell_area ? -2 : next++;
  }
  std::vector<P2> pts;
  pts.reserve(at.size());
  for (const auto& kv : at) pts.emplace_back(kv.first.first, kv.first.second);
  using Result = CGAL::Arr_point_location_result<Arr>::Type;
  std::vector<std::pair<P2, Result>> located;
  CGAL::locate(arr, pts.begin(), pts.end(), std::back_inserter(located));
  std::vector<char> used(static_cast<std::size_t>(next), 0);
  for (const auto& [p, obj] : located) {
    Arr::Face_const_handle f;
    if (const auto* fh = boost::get<Arr::Face_const_handle>(&obj)) f = *fh;
    else if (const auto* he = boost::get<Arr::Halfedge_const_handle>(&obj)) f = (*he)->face();  // on a street line
    else f = boost::get<Arr::Vertex_const_handle>(obj)->incident_halfedges()->face();  // on a street node
    const auto& ids = at.at({CGAL::to_double(p.x()), CGAL::to_double(p.y())});
    int32_t id = -1;
    if (f->is_unbounded()) out.outside += ids.size();
    else if ((id = face_id.at(&*f)) == -2) out.huge += ids.size(), id = -1;
    else used[static_cast<std::size_t>(id)] = 1;
    for (uint32_t i : ids) out.cell_of[i] = id;
  }
  out.cells = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
  return out;
}

int64_t cell_key(const CellMap& cells, const std::vector<Building>& bs, uint32_t i, double grid) {
  if (cells.cell_of[i] >= 0) return cells.cell_of[i];
  // grid squares as negative keys: 2^31 squares a side is far more than any extract needs
  const auto gx = static_cast<int64_t>(std::floor(bs[i].centroid.x / grid)) + (int64_t{1} << 30);
  const auto gy = static_cast<int64_t>(std::floor(bs[i].centroid.y / grid)) + (int64_t{1} << 30);
  return -1 - ((gx << 31) | gy);
}

}  // namespace merian
