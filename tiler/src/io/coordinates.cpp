// The reader's last check: every coordinate of a building is a finite WGS84
// lon/lat inside lon ±180, lat ±90. A NaN, an infinity or 1e308 would make the
// frame, the centroid and the partition non-finite downstream; a point outside
// the range is a projected CRS mistaken for degrees. Such a building is moved
// to `incomplete` with the point and the reason; the rest of the input tiles.
#include <cmath>
#include <cstdio>

#include "merian/pipeline.h"

namespace merian {
namespace {

// Why `p` cannot be a WGS84 position, or nullptr.
const char* bad_lonlat(const LonLat& p) {
  if (!std::isfinite(p.lon) || !std::isfinite(p.lat)) return "non-finite coordinate";
  if (p.lon < -180 || p.lon > 180) return "longitude outside ±180";
  if (p.lat < -90 || p.lat > 90) return "latitude outside ±90";
  return nullptr;
}

std::string first_bad_point(const SourceBuilding& b) {
  auto scan = [](const std::vector<LonLatRing>& rings, const char* kind, std::string& why) {
    for (std::size_t r = 0; r < rings.size() && why.empty(); ++r)
      for (std::size_t i = 0; i < rings[r].size(); ++i)
        if (const char* bad = bad_lonlat(rings[r][i])) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "%s (lon %.10g, lat %.10g) at %s ring %zu point %zu", bad, rings[r][i].lon,
                        rings[r][i].lat, kind, r, i);
          why = buf;
          break;
        }
  };
  std::string why;
  scan(b.outers, "outer", why);
  if (why.empty()) scan(b.inners, "inner", why);
  return why;
}

}  // namespace

std::size_t refuse_invalid_coordinates(SourceData& data) {
  std::size_t kept = 0, refused = 0;
  for (std::size_t i = 0; i < data.buildings.size(); ++i) {
    std::string why = first_bad_point(data.buildings[i]);
    if (!why.empty()) {
      data.incomplete.push_back({data.buildings[i].source_id, std::move(why)});
      ++refused;
      continue;
    }
    if (kept != i) data.buildings[kept] = std::move(data.buildings[i]);
    ++kept;
  }
  data.buildings.resize(kept);
  return refused;
}

}  // namespace merian
