// Frames (docs/tile-format.md "Frames"): WGS84 lon/lat → ECEF → ENU of the
// dataset origin, with GeographicLib (Karney's exact geodetic conversions).
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include <array>
#include <cmath>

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


namespace {

using V = std::array<double, 3>;
V add(const V& a, const V& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V sub(const V& a, const V& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V mul(const V& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V cross(const V& a, const V& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
V unit(const V& a) { return mul(a, 1 / std::sqrt(dot(a, a))); }
V column(const Mat4& m, int c) { return {m[4 * c], m[4 * c + 1], m[4 * c + 2]}; }

// The WGS84 ellipsoid X²/a² + Y²/a² + Z²/b² = 1 (GeographicLib's constants).
struct Ellipsoid {
  double wa, wb;  // 1/a², 1/b²
  Ellipsoid() {
    const auto& e = GeographicLib::Geocentric::WGS84();
    const double a = e.EquatorialRadius(), b = a * (1 - e.Flattening());
    wa = 1 / (a * a), wb = 1 / (b * b);
  }
  // The outward unit normal at a point of the surface (the gradient's direction).
  V normal(const V& p) const { return unit(V{p[0] * wa, p[1] * wa, p[2] * wb}); }
};
const Ellipsoid& wgs84() {
  static const Ellipsoid e;
  return e;
}

// to_enu keeps x, y of lc.Forward(lat, lon, 0) and drops z: the surface point
// is O + xE + yN + zU on the frame's axes. Its z solves the ellipsoid's
// quadratic A z² + B z + C = 0; the root near 0 (upper sheet), written
// without cancellation (C is small: the point is near the surface).
V surface_point(const Frame& f, double x, double y) {
  const Ellipsoid& e = wgs84();
  const Mat4& m = f.enu_to_ecef;
  const V u = column(m, 2), c = add(column(m, 3), add(mul(column(m, 0), x), mul(column(m, 1), y)));
  const double A = (u[0] * u[0] + u[1] * u[1]) * e.wa + u[2] * u[2] * e.wb;
  const double B = 2 * ((c[0] * u[0] + c[1] * u[1]) * e.wa + c[2] * u[2] * e.wb);
  const double C = (c[0] * c[0] + c[1] * c[1]) * e.wa + c[2] * c[2] * e.wb - 1;
  const double z = -2 * C / (B + std::sqrt(std::max(B * B - 4 * A * C, 0.0)));
  return add(c, mul(u, z));
}

// ENU axes at a surface point with unit normal `up` (east = z-axis × up; at a
// pole, where that vanishes, the root frame's east).
void enu_axes(const V& up, const Frame& f, V& east, V& north) {
  const V z{-up[1], up[0], 0};
  east = dot(z, z) > 1e-24 ? unit(z) : column(f.enu_to_ecef, 0);
  north = cross(up, east);
}

}  // namespace

Mat4 tile_frame(const Frame& frame, const Vec2& centre, double height) {
  const V p = surface_point(frame, centre.x, centre.y), up = wgs84().normal(p);
  V east, north;
  enu_axes(up, frame, east, north);
  Mat4 m{};
  for (int r = 0; r < 3; ++r) m[r] = east[r], m[4 + r] = north[r], m[8 + r] = up[r], m[12 + r] = p[r] + height * up[r];
  m[15] = 1;
  return m;
}

Vec3 root_to_ecef(const Frame& frame, const Vec3& q) {
  const V p = surface_point(frame, q.x, q.y), x = add(p, mul(wgs84().normal(p), q.z));
  return {x[0], x[1], x[2]};
}

Box to_tile_frame(const Frame& frame, const Vec3& centre, double height_offset, const Mat4& tile, Mesh& mesh) {
  const V e0 = column(frame.enu_to_ecef, 0), n0 = column(frame.enu_to_ecef, 1), u0 = column(frame.enu_to_ecef, 2);
  const V te = column(tile, 0), tn = column(tile, 1), tu = column(tile, 2), to = column(tile, 3);
  const bool normals = mesh.normals.size() == mesh.positions.size();
  Box box;
  for (std::size_t v = 0; 3 * v + 2 < mesh.positions.size(); ++v) {
    float* pos = &mesh.positions[3 * v];
    // glTF y-up (east, up, -north) relative to the centre → root frame
    const double x = centre.x + pos[0], y = centre.y - pos[2], h = centre.z + pos[1] + height_offset;
    const V s = surface_point(frame, x, y), up = wgs84().normal(s);
    const V d = sub(add(s, mul(up, h)), to);
    const double le = dot(d, te), ln = dot(d, tn), lu = dot(d, tu);
    pos[0] = float(le), pos[1] = float(lu), pos[2] = float(-ln);
    box.add(Vec3{le, ln, lu});
    if (!normals) continue;
    // The map's Jacobian has columns ∂/∂x = E0 − (up·E0)/(up·U0) U0 (the
    // surface point moves along U0 to stay on the ellipsoid), likewise ∂/∂y,
    // and ∂/∂h = up; normals go by its inverse transpose (rows of J⁻¹ are
    // the columns' pairwise cross products over det J, which is positive).
    const double k = 1 / dot(up, u0);
    const V c0 = sub(e0, mul(u0, dot(up, e0) * k)), c1 = sub(n0, mul(u0, dot(up, n0) * k));
    float* nv = &mesh.normals[3 * v];
    const double nx = nv[0], ny = -nv[2], nz = nv[1];
    if (nx == 0 && ny == 0 && nz == 0) continue;
    const V n = unit(add(add(mul(cross(c1, up), nx), mul(cross(up, c0), ny)), mul(cross(c0, c1), nz)));
    nv[0] = float(dot(n, te)), nv[1] = float(dot(n, tu)), nv[2] = float(-dot(n, tn));
  }
  return box;
}

LonLat to_lonlat(const Frame& frame, const Vec2& enu) {
  const V p = surface_point(frame, enu.x, enu.y);
  double lat, lon, h;
  GeographicLib::Geocentric::WGS84().Reverse(p[0], p[1], p[2], lat, lon, h);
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
