// Cell-based aggregation of one level (Glander & Döllner 2009, "Abstract
// representations for interactive visualization of virtual 3D city
// models"; docs/tile-format.md "Levels"). Per cell:
//  1. height outliers (towers, churches not in the landmark tier) leave the
//     block and stay as their own simplified solids;
//  2. the other footprints are unioned and closed by the tolerance r
//     (buffer +r then −r: gaps narrower than 2r between neighbours fill, the
//     block becomes one solid), then opened by r/2 (−r/2, +r/2: parts
//     thinner than a pixel go), then simplified (Douglas–Peucker, r);
//  3. polygons and courtyards smaller than a pixel (r²) go;
//  4. the block stands at the members' area-weighted mean height.
// A closed part that opening would remove whole but that covers at least a
// pixel (r²) stays as closed: a row of houses narrower than a pixel is still
// drawn, only what is smaller than a pixel goes.
#include <algorithm>
#include <cmath>
#include <map>

#include "bg.h"
#include "mean_height.h"
#include "nearest.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

using namespace bgx;

Multi buffered(const Multi& m, double d) {
  Multi out;
  if (m.empty()) return out;
  // miter joins keep right-angled blocks right-angled (round joins would add arcs)
  bg::strategy::buffer::distance_symmetric<double> dist(d);
  bg::strategy::buffer::join_miter join(2.0);
  bg::strategy::buffer::end_flat end;
  bg::strategy::buffer::point_square point;
  bg::strategy::buffer::side_straight side;
  bg::buffer(m, out, dist, side, join, end, point);
  return out;
}

// Closing by r (grow, then shrink). Boost 1.74's negative buffer of a
// multipolygon can lose a whole polygon (four 30 m houses of one block at
// r = 0.28 m: three came back, tests/data/tiler/all_landmark_cell.osm). A
// closing contains what it closes, so a grown polygon with nothing left of it
// is shrunk alone, or else keeps the footprints it grew from.
Multi closing(const Multi& m, double r) {
  const Multi grown = buffered(m, r);
  Multi out = buffered(grown, -r);
  for (const auto& g : grown) {
    if (bg::intersects(g, out)) continue;  // grown polygons are disjoint: its own part is there
    Multi alone = buffered(Multi{g}, -r);
    if (alone.empty())
      for (const auto& q : m)
        if (bg::within(q, g)) alone.push_back(q);
    out.insert(out.end(), alone.begin(), alone.end());
  }
  return out;
}

double half_diagonal(const std::vector<Polygon>& polys) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : polys)
    for (const auto& v : p.outer) x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
  return x0 > x1 ? 0 : 0.5 * std::hypot(x1 - x0, y1 - y0);
}

// Union of many polygons as a balanced tree of pairwise unions.
Multi union_all(std::vector<Multi> parts) {
  if (parts.empty()) return {};
  while (parts.size() > 1) {
    std::vector<Multi> next;
    for (std::size_t i = 0; i + 1 < parts.size(); i += 2) {
      Multi u;
      bg::union_(parts[i], parts[i + 1], u);
      next.push_back(std::move(u));
    }
    if (parts.size() % 2) next.push_back(std::move(parts.back()));
    parts = std::move(next);
  }
  return std::move(parts.front());
}

// Simplified, with polygons and holes below `min_area` removed. Douglas–Peucker
// can make a ring cross itself: such a polygon keeps its unsimplified form.
Multi simplified(const Multi& m, double tol, double min_area) {
  Multi out;
  for (const auto& q : m) {
    if (std::fabs(bg::area(q)) < min_area) continue;
    Poly s;
    bg::simplify(q, s, tol);
    if (!bg::is_valid(s) || std::fabs(bg::area(s)) < min_area) s = q;
    Poly kept;
    kept.outer() = s.outer();
    for (const auto& h : s.inners()) {
      Poly hp;
      hp.outer() = h;
      if (std::fabs(bg::area(hp)) >= min_area) kept.inners().push_back(h);
    }
    out.push_back(std::move(kept));
  }
  return out;
}

// Whether rings of one shape meet: vertices closer than `eps` (the same point
// once quantised: two blocks touching at a corner, a courtyard touching the
// outline, a ring's tiny segment) or two polygons that touch or overlap (a
// touching vertex that simplification moved onto an edge). Such a prism has
// edges used by more than two faces: no closed 2-manifold (docs/tile-format.md
// "Levels", and shadow volumes need closed casters).
bool rings_meet(const Multi& m, double eps) {
  std::vector<Pt> pts;
  for (const auto& q : m) {
    auto ring = [&](const Poly::ring_type& r) {
      for (std::size_t i = 0; i + 1 < r.size(); ++i) pts.push_back(r[i]);
    };
    ring(q.outer());
    for (const auto& h : q.inners()) ring(h);
  }
  std::sort(pts.begin(), pts.end(), [](const Pt& a, const Pt& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = i + 1; j < pts.size() && pts[j].x() - pts[i].x() < eps; ++j)
      if (std::hypot(pts[j].x() - pts[i].x(), pts[j].y() - pts[i].y()) < eps) return true;
  std::vector<bg::model::box<Pt>> boxes;
  for (const auto& q : m) boxes.push_back(bg::return_envelope<bg::model::box<Pt>>(q));
  for (std::size_t a = 0; a < m.size(); ++a)
    for (std::size_t b = a + 1; b < m.size(); ++b)
      if (bg::intersects(boxes[a], boxes[b]) && bg::intersects(m[a], m[b])) return true;
  return false;
}

// A shape whose rings meet, parted: its polygons unioned (overlaps merge),
// then eroded by `eps` (touching points open into gaps of at least 2 eps,
// which quantisation keeps apart) and cleared of segments shorter than eps.
// The erosion is part of the depicted shape, so the measured error holds it.
Multi parted(const Multi& m, double eps) {
  if (m.empty() || !rings_meet(m, eps)) return m;
  std::vector<Multi> parts;
  for (const auto& q : m) parts.push_back(Multi{q});
  const Multi merged = union_all(std::move(parts));
  for (double d = eps; d <= 4 * eps; d *= 2) {
    const Multi eroded = simplified(buffered(merged, -d), eps, 0);
    if (!eroded.empty() && !rings_meet(eroded, eps)) return eroded;
  }
  return m;  // left as it was: the read-back check counts it
}

}  // namespace

std::vector<Polygon> simplify_footprint(const std::vector<Polygon>& polys, double tolerance) {
  return from_bg(simplified(to_bg(polys), tolerance, 0));
}

GenLevel generalize_level(const std::vector<Building>& bs, const std::vector<uint32_t>& members, const CellMap& cells,
                          double tol, const GeneralizeOptions& opt) {
  GenLevel out;
  const double grid = std::max(opt.min_grid, opt.grid_pixels * tol);
  const double pixel_area = tol * tol;
  std::map<int64_t, std::vector<uint32_t>> by_cell;
  for (uint32_t i : members)
    if (!bs[i].footprint.empty()) by_cell[cell_key(cells, bs, i, grid)].push_back(i);
  out.cells = by_cell.size();
  std::vector<GenSolid> outliers;
  for (auto& [key, ids] : by_cell) {
    std::sort(ids.begin(), ids.end());
    double wa = 0, wh = 0;
    for (uint32_t i : ids) wa += bs[i].area, wh += bs[i].area * mean_height(bs[i]);
    const double cell_h = wa > 0 ? wh / wa : 0;
    std::vector<uint32_t> block;
    std::vector<Polygon> original;
    const std::size_t first_outlier = outliers.size();
    for (uint32_t i : ids) {
      const Building& b = bs[i];
      original.insert(original.end(), b.footprint.begin(), b.footprint.end());
      const double h = mean_height(b);
      if (ids.size() > 1 && h > opt.outlier_factor * cell_h && h - cell_h > opt.outlier_min_excess) {
        GenSolid s;
        // an outlier is drawn whatever its size: it is what the skyline is made of
        s.footprint = simplify_footprint(b.footprint, tol);
        // its roof stays where it is at least a pixel high, else the prism stands at the mean height
        s.keep_roof = b.roof.height >= tol;
        s.height = s.keep_roof ? b.height : h;
        if (!s.keep_roof) out.error_z = std::max(out.error_z, 0.5 * std::min(b.roof.height, b.height));
        s.members = {i};
        s.outlier = true;
        outliers.push_back(std::move(s));
        ++out.outliers;
        continue;
      }
      block.push_back(i);
    }
    std::vector<Polygon> depicted;
    for (std::size_t k = first_outlier; k < outliers.size(); ++k)
      depicted.insert(depicted.end(), outliers[k].footprint.begin(), outliers[k].footprint.end());
    if (!block.empty()) {
      std::vector<Multi> parts;
      double ba = 0, bh = 0;
      for (uint32_t i : block) {
        parts.push_back(to_bg(bs[i].footprint));
        ba += bs[i].area, bh += bs[i].area * mean_height(bs[i]);
      }
      const Multi closed = closing(union_all(std::move(parts)), tol);
      Multi opened = buffered(buffered(closed, -tol / 2), tol / 2);
      // opening takes thin parts off blocks; a whole narrow building of at
      // least a pixel's area stays as it was closed (a row house 5 m wide is
      // still drawn at a 6 m pixel)
      for (const auto& q : closed)
        if (std::fabs(bg::area(q)) >= pixel_area && !bg::intersects(q, opened)) opened.push_back(q);
      // where rings meet, parted by 1/64 of a pixel (far above the position quantum)
      const Multi final_shape = parted(simplified(opened, tol, pixel_area), tol / 64);
      GenSolid s;
      s.footprint = from_bg(final_shape);
      s.height = ba > 0 ? bh / ba : 0;
      s.members = block;
      if (s.footprint.empty()) {
        out.below_pixel += static_cast<long>(block.size());
      } else {
        out.merged += static_cast<long>(block.size());
        for (uint32_t i : block)
          out.error_z = std::max(out.error_z, std::fabs(mean_height(bs[i]) - s.height) + 0.5 * std::min(bs[i].roof.height, bs[i].height));
        depicted.insert(depicted.end(), s.footprint.begin(), s.footprint.end());
        out.solids.push_back(std::move(s));
      }
    }
    // The Hausdorff distance, one building at a time on the way in: a building
    // drawn as nothing (below a pixel) or merged away deviates by at most its
    // own extent, not by the distance to the next block.
    // Only what can raise the error is measured (the value is the same): a
    // building whose capped distance (its extent) is not above the error so
    // far is not sampled. (A covered_by test to skip the buildings the
    // depiction covers cost more than the sampling it saved: Boost's areal
    // relate computes all turns, rescaled — Helsinki 2 x 2, 16,400 vs 12,090
    // perf samples for the run.)
    const double step = std::max(tol / 4, 0.25);
    double e = directed_hausdorff(depicted, original, step);
    const Multi shown = to_bg(depicted);
    const PolygonSet shown_set(shown);
    for (uint32_t i : ids) {
      const double extent = half_diagonal(bs[i].footprint);
      if (extent <= e) continue;
      if (shown.empty()) {
        e = extent;
        continue;
      }
      const Multi own = to_bg(bs[i].footprint);
      if (own.empty()) continue;
      e = std::min(directed_sampled(own, shown_set, step, e, extent), extent);
    }
    out.error_xy = std::max(out.error_xy, e);
  }
  // outliers after the blocks, by building index: a stable order
  std::sort(outliers.begin(), outliers.end(), [](const GenSolid& a, const GenSolid& b) { return a.members < b.members; });
  for (auto& s : outliers) out.solids.push_back(std::move(s));
  return out;
}

}  // namespace merian
