// Ground features (docs/tile-format.md "Ground features"): streets, rails, paths and
// small waterways are OSM lines drawn as areas of a width (the way's `width`
// tag, else the class width of config/ground.json), as in the seed's city
// models where streets are ground geometry under the buildings (Döllner &
// Buchholz §5.4); water, green and wood areas are OSM areas; the sea comes
// from the coastline (ground_sea.cpp). Overlaps are resolved per tile
// (build_ground_tile), not here: here every feature keeps its whole area.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "../generalize/bg.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

namespace bg = boost::geometry;
using bgx::Multi;
using bgx::Poly;
using bgx::Pt;

// The width tag in metres ("7", "7 m", "7.5m"), or 0 if it is no plain
// metre value in (0, 100] (feet and inches, ranges, words: the class width).
double parse_width(const std::string& s) {
  const char* p = s.c_str();
  char* end = nullptr;
  const double v = std::strtod(p, &end);
  if (end == p || !std::isfinite(v) || !(v > 0) || v > 100) return 0;
  while (*end == ' ') ++end;
  if (*end == 'm' && end[1] == 0) return v;
  return *end == 0 ? v : 0;
}

Box bounds_of(const std::vector<Polygon>& ps) {
  Box b;
  for (const auto& p : ps)
    for (const auto& v : p.outer) b.add(Vec3{v.x, v.y, 0});
  return b;
}

// Round joins whose chords stay within `error` of the circle of radius r.
int circle_points(double r, double error) {
  if (r <= error) return 8;
  const double n = M_PI / std::acos(1 - error / r);
  return std::clamp(static_cast<int>(std::ceil(n)) * 2, 8, 36);
}

Multi buffer_line(const Ring& pts, double width, double error) {
  bg::model::linestring<Pt> ls;
  for (const auto& v : pts)
    if (ls.empty() || v.x != ls.back().x() || v.y != ls.back().y()) ls.emplace_back(v.x, v.y);
  Multi out;
  if (ls.size() < 2) return out;
  const int n = circle_points(width / 2, error);
  bg::buffer(ls, out, bg::strategy::buffer::distance_symmetric<double>(width / 2), bg::strategy::buffer::side_straight(),
             bg::strategy::buffer::join_round(n), bg::strategy::buffer::end_flat(), bg::strategy::buffer::point_circle(n));
  return out;
}

// Outer rings united, inner rings cut out; false (and `why`) for a ring that
// is not a simple polygon.
bool area_of(const std::vector<Ring>& outers, const std::vector<Ring>& inners, Multi& out, std::string& why) {
  auto unite = [&](const std::vector<Ring>& rings, Multi& m) {
    for (const auto& r : rings) {
      if (r.size() < 3) continue;
      Poly p;
      bgx::to_ring(r, p.outer());
      bg::correct(p);
      std::string reason;
      if (!bg::is_valid(p, reason)) {
        why = "ring is not a simple polygon (" + reason + ")";
        return false;
      }
      Multi u;
      bg::union_(m, p, u);
      m = std::move(u);
    }
    return true;
  };
  Multi o, h;
  if (!unite(outers, o) || !unite(inners, h)) return false;
  if (h.empty()) out = std::move(o);
  else bg::difference(o, h, out);
  if (out.empty()) why = "area is empty";
  return !out.empty();
}

}  // namespace

std::vector<GroundFeature> make_ground_features(const std::vector<Line>& lines, const std::vector<SourceArea>& areas,
                                                const Frame& frame, const Box& extent, const GroundRules& rules,
                                                const GroundOptions& opt, GroundStats& stats,
                                                std::vector<Incomplete>& incomplete) {
  std::vector<GroundFeature> out;
  auto keep = [&](std::string id, Surface cls, const Multi& m) {
    GroundFeature f{std::move(id), cls, bgx::from_bg(m), {}};
    f.bounds = bounds_of(f.area);
    out.push_back(std::move(f));
  };
  auto refuse = [&](const std::string& id, const std::string& why) {
    incomplete.push_back({id, why});
    stats.invalid.add(why.substr(0, why.find(" (")));
  };
  for (const auto& l : lines) {
    const GroundRules::LineRule* rule = ground_line_rule(rules, l.kind);
    if (!rule) continue;  // the coastline and cell-only kinds: no area of their own
    double w = parse_width(l.width);
    if (w > 0) ++stats.width_tag;
    else w = rule->width;
    try {
      Multi m = buffer_line(l.points, w, opt.max_segment_error);
      if (m.empty()) {
        refuse(l.source_id, "line has no length");
        continue;
      }
      keep(l.source_id, rule->cls, m);
      ++stats.lines;
    } catch (const std::exception& e) {
      refuse(l.source_id, std::string("line cannot be buffered (") + e.what() + ")");
    }
  }
  for (const auto& a : areas) {
    Surface cls = Surface::green;
    bool known = false;
    for (const auto& r : rules.areas)
      if (a.cls == ground_class_name(r.cls)) cls = r.cls, known = true;
    if (!known) {
      refuse(a.source_id, "unknown ground class " + a.cls);
      continue;
    }
    std::vector<Ring> outers(a.outers.size()), inners(a.inners.size());
    for (std::size_t i = 0; i < a.outers.size(); ++i) to_enu(frame, a.outers[i], outers[i]);
    for (std::size_t i = 0; i < a.inners.size(); ++i) to_enu(frame, a.inners[i], inners[i]);
    try {
      Multi m;
      std::string why;
      if (!area_of(outers, inners, m, why)) {
        refuse(a.source_id, why);
        continue;
      }
      keep(a.source_id, cls, m);
      ++stats.areas;
    } catch (const std::exception& e) {
      refuse(a.source_id, std::string("area cannot be assembled (") + e.what() + ")");
    }
  }
  if (!extent.empty()) {
    std::vector<Polygon> sea;
    try {
      sea = make_sea(lines, extent);
    } catch (const std::exception& e) {
      refuse("coastline", std::string("sea cannot be assembled from the coastline (") + e.what() + ")");
    }
    if (!sea.empty()) {
      GroundFeature f{"coastline", rules.coastline, std::move(sea), {}};
      f.bounds = bounds_of(f.area);
      out.push_back(std::move(f));
      ++stats.sea;
    }
  }
  return out;
}

}  // namespace merian
