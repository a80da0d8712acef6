// The model stage for one source object (frame → repair → heights →
// metadata), and the building:part rule.
//
// building:part (Simple 3D Buildings): every part is a feature of its own. An
// outline whose parts cover at least half of its area (parts are matched to
// the outline containing their centroid) is represented by its parts: it stays
// a feature — one row of the property table with its name and tags, fallback
// "represented_by_parts" — but keeps no geometry of its own, so parts and
// outline don't overlap. Its partition point is its first part's centroid, so
// it lands in the same tile as (one of) its parts.
#include <algorithm>
#include <unordered_map>

#include "geometry2d.h"
#include "merian/pipeline.h"

namespace merian {

Building build_building(const SourceBuilding& src, const Frame& frame, const RepairOptions& ropt,
                        const HeightOptions& hopt, Counters& invalid_tags) {
  Building b;
  b.source_id = src.source_id;
  b.is_part = src.is_part;
  if (const auto* v = src.tags.find("name")) b.name = *v;
  if (const auto* v = src.tags.find(src.is_part ? "building:part" : "building")) b.building = *v;
  std::vector<Ring> outers(src.outers.size()), inners(src.inners.size());
  for (std::size_t i = 0; i < outers.size(); ++i) to_enu(frame, src.outers[i], outers[i]);
  for (std::size_t i = 0; i < inners.size(); ++i) to_enu(frame, src.inners[i], inners[i]);
  b.footprint = repair_footprint(outers, inners, ropt, b.fallbacks);
  if (b.footprint.empty()) {
    b.fallbacks.emplace_back("no_footprint");
    // keep a partition point: the mean of whatever vertices there were
    double n = 0;
    for (const auto& r : outers)
      for (const auto& p : r)
        if (std::isfinite(p.x) && std::isfinite(p.y)) b.centroid.x += p.x, b.centroid.y += p.y, n += 1;
    if (n > 0) b.centroid.x /= n, b.centroid.y /= n;
  } else {
    double wx = 0, wy = 0;
    for (const auto& poly : b.footprint) {
      double a = geo2::signed_area(poly.outer);
      Vec2 c = geo2::centroid(poly.outer);
      wx += c.x * a, wy += c.y * a;
      for (const auto& h : poly.holes) {
        const double ha = geo2::signed_area(h);  // negative
        const Vec2 hc = geo2::centroid(h);
        wx += hc.x * ha, wy += hc.y * ha;
        a += ha;
      }
      b.area += a;
    }
    b.centroid = b.area > 0 ? Vec2{wx / b.area, wy / b.area} : geo2::centroid(b.footprint[0].outer);
  }
  resolve_heights(src.tags, hopt, b, invalid_tags);
  return b;
}

long apply_building_parts(std::vector<Building>& buildings) {
  // Uniform grid over outline bounding boxes, to find the outline that holds
  // a part's centroid without testing every pair.
  constexpr double cell = 100.0;
  auto key = [](long i, long j) { return (static_cast<uint64_t>(i + (1 << 30)) << 32) | static_cast<uint32_t>(j + (1 << 30)); };
  std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
  for (uint32_t i = 0; i < buildings.size(); ++i) {
    const Building& b = buildings[i];
    if (b.is_part || b.footprint.empty()) continue;
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& p : b.footprint)
      for (const auto& v : p.outer) x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    for (long gi = static_cast<long>(std::floor(x0 / cell)); gi <= static_cast<long>(std::floor(x1 / cell)); ++gi)
      for (long gj = static_cast<long>(std::floor(y0 / cell)); gj <= static_cast<long>(std::floor(y1 / cell)); ++gj)
        grid[key(gi, gj)].push_back(i);
  }
  std::vector<double> covered(buildings.size(), 0.0);
  std::vector<int64_t> first_part(buildings.size(), -1);
  for (uint32_t i = 0; i < buildings.size(); ++i) {
    const Building& part = buildings[i];
    if (!part.is_part || part.footprint.empty()) continue;
    auto it = grid.find(key(static_cast<long>(std::floor(part.centroid.x / cell)),
                            static_cast<long>(std::floor(part.centroid.y / cell))));
    if (it == grid.end()) continue;
    for (uint32_t o : it->second) {
      bool in = false;
      for (const auto& poly : buildings[o].footprint) in = in || geo2::inside(poly.outer, part.centroid);
      if (!in) continue;
      covered[o] += part.area;
      if (first_part[o] < 0) first_part[o] = i;  // buildings are sorted by source id
      break;
    }
  }
  long n = 0;
  for (uint32_t o = 0; o < buildings.size(); ++o) {
    Building& b = buildings[o];
    if (first_part[o] < 0 || covered[o] < 0.5 * b.area) continue;
    b.footprint.clear();
    b.centroid = buildings[first_part[o]].centroid;
    b.fallbacks.emplace_back("represented_by_parts");
    ++n;
  }
  return n;
}

void Counters::add(std::string_view key, long n) {
  auto it = std::lower_bound(items.begin(), items.end(), key,
                             [](const auto& kv, std::string_view k) { return kv.first < k; });
  if (it != items.end() && it->first == key) it->second += n;
  else items.emplace(it, std::string(key), n);
}

long Counters::get(std::string_view key) const {
  auto it = std::lower_bound(items.begin(), items.end(), key,
                             [](const auto& kv, std::string_view k) { return kv.first < k; });
  return it != items.end() && it->first == key ? it->second : 0;
}

}  // namespace merian
