// Frames (docs/tile-format.md "Frames"): WGS84 lon/lat → ECEF → ENU of the
// dataset origin, with GeographicLib (Karney's exact geodetic conversions).
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include "merian/pipeline.h"

namespace merian {

Frame make_frame(const SourceData& data) {
  double lo_lon = 1e9, hi_lon = -1e9, lo_lat = 1e9, hi_lat = -1e9;
  auto grow = [&](const LonLatRing& r) {
    for (const auto& p : r) {
      if (!std::isfinite(p.lon) || !std::isfinite(p.lat)) continue;
      lo_lon = std::min(lo_lon, p.lon), hi_lon = std::max(hi_lon, p.lon);
      lo_lat = std::min(lo_lat, p.lat), hi_lat = std::max(hi_lat, p.lat);
    }
  };
  for (const auto& b : data.buildings)
    for (const auto& r : b.outers) grow(r);
  Frame f;
  if (lo_lon <= hi_lon) {
    f.lon0 = 0.5 * (lo_lon + hi_lon);
    f.lat0 = 0.5 * (lo_lat + hi_lat);
  }
  double X, Y, Z;
  std::vector<double> M(9);  // ENU → ECEF rotation, row-major (GeographicLib)
  GeographicLib::Geocentric::WGS84().Forward(f.lat0, f.lon0, f.h0, X, Y, Z, M);
  // column-major 4x4: columns are the east, north, up axes and the origin.
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) f.enu_to_ecef[4 * c + r] = M[3 * r + c];
  f.enu_to_ecef[12] = X, f.enu_to_ecef[13] = Y, f.enu_to_ecef[14] = Z, f.enu_to_ecef[15] = 1;
  return f;
}

void to_enu(const Frame& frame, const LonLatRing& in, Ring& out) {
  const GeographicLib::LocalCartesian lc(frame.lat0, frame.lon0, frame.h0, GeographicLib::Geocentric::WGS84());
  out.clear();
  out.reserve(in.size());
  double x, y, z;
  for (const auto& p : in) {
    lc.Forward(p.lat, p.lon, 0.0, x, y, z);
    out.push_back({x, y});
  }
}

LonLat to_lonlat(const Frame& frame, const Vec2& enu) {
  const GeographicLib::LocalCartesian lc(frame.lat0, frame.lon0, frame.h0, GeographicLib::Geocentric::WGS84());
  double lat, lon, h;
  lc.Reverse(enu.x, enu.y, 0.0, lat, lon, h);
  return {lon, lat};
}

std::vector<Line> project_lines(const Frame& frame, const std::vector<SourceLine>& lines) {
  std::vector<Line> out(lines.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    out[i].kind = lines[i].kind;
    out[i].source_id = lines[i].source_id;
    out[i].width = lines[i].width;
    out[i].cell_border = lines[i].cell_border;
    to_enu(frame, lines[i].points, out[i].points);
  }
  return out;
}

}  // namespace merian
