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

#include "footprint_cap.h"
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
  if (!src.entrances.empty()) {
    to_enu(frame, src.entrances, b.entrances);
  }
  b.footprint = repair_footprint(outers, inners, ropt, b.fallbacks);
  if (footprint_vertices(b.footprint) > kMaxFootprintVertices) {
    b.fallbacks.emplace_back("footprint_vertex_cap");
    const auto [capped_outers, capped_inners] = simplify_to_vertex_cap(b.footprint, kMaxFootprintVertices);
    b.footprint = repair_footprint(capped_outers, capped_inners, ropt, b.fallbacks);
  }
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
  // Each part belongs to the lowest-index outline holding its centroid. The
  // parts are indexed on a uniform grid by centroid cell; an outline visits
  // the cells of its bounding box, or, when it covers more cells than there
  // are parts (a 10° × 10° outline is 10^8 cells of 100 m), tests every
  // part's centroid against its box instead: the work per outline is bounded
  // by the part count, and zero when there are no parts.
  constexpr double cell = 100.0;
  auto key = [](long i, long j) { return (static_cast<uint64_t>(i + (1 << 30)) << 32) | static_cast<uint32_t>(j + (1 << 30)); };
  auto cell_of = [&](double v) { return static_cast<long>(std::floor(v / cell)); };
  std::vector<uint32_t> parts;
  std::unordered_map<uint64_t, std::vector<uint32_t>> grid;
  for (uint32_t i = 0; i < buildings.size(); ++i) {
    const Building& part = buildings[i];
    if (!part.is_part || part.footprint.empty()) continue;
    parts.push_back(i);
    grid[key(cell_of(part.centroid.x), cell_of(part.centroid.y))].push_back(i);
  }
  std::vector<int64_t> owner(buildings.size(), -1);
  for (uint32_t o = 0; o < buildings.size() && !parts.empty(); ++o) {
    const Building& b = buildings[o];
    if (b.is_part || b.footprint.empty()) continue;
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& p : b.footprint)
      for (const auto& v : p.outer) x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    auto claim = [&](uint32_t i) {
      if (owner[i] >= 0) return;
      for (const auto& poly : b.footprint)
        if (geo2::inside(poly.outer, buildings[i].centroid)) return void(owner[i] = o);
    };
    const long gi0 = cell_of(x0), gi1 = cell_of(x1), gj0 = cell_of(y0), gj1 = cell_of(y1);
    if (double(gi1 - gi0 + 1) * double(gj1 - gj0 + 1) > double(parts.size())) {
      for (uint32_t i : parts) {
        const long ci = cell_of(buildings[i].centroid.x), cj = cell_of(buildings[i].centroid.y);
        if (ci >= gi0 && ci <= gi1 && cj >= gj0 && cj <= gj1) claim(i);
      }
      continue;
    }
    for (long gi = gi0; gi <= gi1; ++gi)
      for (long gj = gj0; gj <= gj1; ++gj)
        if (auto it = grid.find(key(gi, gj)); it != grid.end())
          for (uint32_t i : it->second) claim(i);
  }
  std::vector<double> covered(buildings.size(), 0.0);
  std::vector<int64_t> first_part(buildings.size(), -1);
  for (uint32_t i : parts) {  // ascending: buildings are sorted by source id
    if (owner[i] < 0) continue;
    covered[owner[i]] += buildings[i].area;
    if (first_part[owner[i]] < 0) first_part[owner[i]] = i;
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
