// Frames (docs/tile-format.md "Frames"): the root plane's exact inverse, tile
// frames on the ellipsoid, and a run over a 200 km extent whose tiles, taken
// through their transforms to WGS84, put every base on the ellipsoid (and
// every corner on its input point) within 1 cm.
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "merian/pipeline.h"
#include "merian/tile_reader.h"
#include "run_helpers.h"

namespace merian {
namespace {

using GeographicLib::Geocentric;

Frame frame_at(double lon, double lat) {
  SourceData d;
  SourceBuilding b;
  b.outers.push_back({{lon, lat}, {lon, lat}});
  d.buildings.push_back(b);
  return make_frame(d);
}

double distance(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.y - b.y, a.z - b.z); }

Vec3 ecef(double lon, double lat, double h) {
  Vec3 p;
  Geocentric::WGS84().Forward(lat, lon, h, p.x, p.y, p.z);
  return p;
}

TEST(Geodesy, ToLonLatInvertsToEnuAt150Km) {
  const Frame f = frame_at(25, 60);
  for (double d : {0.0, 1e3, 1e4, 1.5e5}) {
    const LonLatRing in = {{25 + d / 55600, 60 - d / 111300}};
    Ring out;
    to_enu(f, in, out);
    const LonLat back = to_lonlat(f, out[0]);
    // 1e-10 degrees: about 1 cm
    EXPECT_NEAR(back.lon, in[0].lon, 1e-10) << d;
    EXPECT_NEAR(back.lat, in[0].lat, 1e-10) << d;
  }
}

TEST(Geodesy, TileFrameAtTheOriginIsTheRootFrame) {
  const Frame f = frame_at(-70.6, -33.4);
  const Mat4 t = tile_frame(f, {0, 0});
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(t[i], f.enu_to_ecef[i], i >= 12 ? 1e-6 : 1e-12) << i;
}

TEST(Geodesy, TileFrameIsGeographicLibsEnuUnderTheCentre) {
  const Frame f = frame_at(25, 60);
  const Vec2 c{80000, -60000};
  const LonLat ll = to_lonlat(f, c);
  std::vector<double> m(9);
  double X, Y, Z;
  Geocentric::WGS84().Forward(ll.lat, ll.lon, 0, X, Y, Z, m);
  const Mat4 t = tile_frame(f, c);
  for (int col = 0; col < 3; ++col)
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(t[4 * col + r], m[3 * r + col], 1e-12);
  EXPECT_NEAR(distance({t[12], t[13], t[14]}, {X, Y, Z}), 0, 1e-6);
}

// A wall 100 km from the origin: its vertices land on their lon/lat at their
// height, its horizontal normal stays horizontal, an up normal points up.
TEST(Geodesy, ContentMovesExactlyIntoItsTileFrame) {
  const Frame f = frame_at(25, 60);
  const Vec3 centre{70000, 70000, 0};
  const Mat4 t = tile_frame(f, {centre.x, centre.y});
  Mesh m;
  // glTF y-up, relative to the centre: (east, up, -north)
  const double pts[][3] = {{-300, 0, 200}, {-300, 25, 200}, {400, 0, -350}, {400, 25, -350}};
  for (const auto& p : pts) {
    m.positions.insert(m.positions.end(), {float(p[0]), float(p[1]), float(p[2])});
    m.normals.insert(m.normals.end(), {1, 0, 0});
    m.feature_ids.push_back(0);
  }
  m.normals[3] = 0, m.normals[4] = 1;  // vertex 1 faces up
  Mesh moved = m;
  to_tile_frame(f, centre, 0, t, moved);
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const LonLat ll = to_lonlat(f, {centre.x + m.positions[3 * v], centre.y - m.positions[3 * v + 2]});
    const double e = moved.positions[3 * v], u = moved.positions[3 * v + 1], n = -moved.positions[3 * v + 2];
    const Vec3 w{t[0] * e + t[4] * n + t[8] * u + t[12], t[1] * e + t[5] * n + t[9] * u + t[13], t[2] * e + t[6] * n + t[10] * u + t[14]};
    EXPECT_LT(distance(w, ecef(ll.lon, ll.lat, m.positions[3 * v + 1])), 0.002) << v;
    // the normal against the ellipsoid's up there
    std::vector<double> r(9);
    double X, Y, Z;
    Geocentric::WGS84().Forward(ll.lat, ll.lon, 0, X, Y, Z, r);
    const double ne = moved.normals[3 * v], nu = moved.normals[3 * v + 1], nn = -moved.normals[3 * v + 2];
    double up = 0;
    for (int k = 0; k < 3; ++k) up += (t[k] * ne + t[4 + k] * nn + t[8 + k] * nu) * r[3 * k + 2];
    EXPECT_NEAR(up, v == 1 ? 1.0 : 0.0, 1e-5) << v;
  }
}

// 3 × 3 clusters of five 12 m LoD1 boxes, 10 m high, 100 km apart (a 200 km
// extent): one flat frame would put the outer ones about 785 m above the ellipsoid.
std::string write_extent(const std::string& dir, std::vector<Vec3>& corners_ecef, double offset) {
  std::string s = R"({"type":"FeatureCollection","features":[)";
  const double lon0 = 25, lat0 = 60, km_lon = 1 / (111.32 * std::cos(lat0 * M_PI / 180)), km_lat = 1 / 110.6;
  int id = 0;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = 0; k < 5; ++k) {
        const double x = lon0 + i * 100 * km_lon + k * 0.03 * km_lon, y = lat0 + j * 100 * km_lat;
        const double dx = 0.012 * km_lon, dy = 0.012 * km_lat;
        const double ring[5][2] = {{x, y}, {x + dx, y}, {x + dx, y + dy}, {x, y + dy}, {x, y}};
        s += std::string(id ? "," : "") + R"({"type":"Feature","properties":{"id":"b)" + std::to_string(id) +
             R"(","height":10},"geometry":{"type":"Polygon","coordinates":[[)";
        ++id;
        for (int c = 0; c < 5; ++c) {
          char buf[96];
          std::snprintf(buf, sizeof buf, "%s[%.10f,%.10f]", c ? "," : "", ring[c][0], ring[c][1]);
          s += buf;
          if (c < 4)
            for (double h : {0.0, 10.0}) corners_ecef.push_back(ecef(ring[c][0], ring[c][1], h + offset));
        }
        s += "]]}}";
      }
  s += "]}";
  const std::string path = dir + "/extent.geojson";
  std::ofstream(path) << s;
  return path;
}

struct Worst {
  double base = 0, corner = 0;  // leaves: |h - 0 or 10|, distance to the nearest input corner
  std::size_t leaves = 0, vertices = 0;
};

Worst measure(const std::string& out, const std::vector<Vec3>& corners, double offset) {
  Worst w;
  const auto ts = nlohmann::json::parse(std::ifstream(out + "/tileset.json"));
  std::function<void(const nlohmann::json&, const Mat4&)> walk = [&](const nlohmann::json& t, const Mat4& parent) {
    Mat4 m = parent;
    if (t.contains("transform")) {
      Mat4 own{};
      for (int i = 0; i < 16; ++i) own[i] = t["transform"][i].get<double>();
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
          m[4 * c + r] = 0;
          for (int k = 0; k < 4; ++k) m[4 * c + r] += parent[4 * k + r] * own[4 * c + k];
        }
    }
    if (t.contains("content")) {
      auto tile = read_glb_file(out + "/" + t["content"]["uri"].get<std::string>());
      ASSERT_TRUE(tile.ok());
      // the leaves (the buildings, 12 m wide, are below a pixel of every generalized level)
      ASSERT_FALSE(t.contains("children"));
      for (const auto& p : tile.value->primitives) {
        for (std::size_t v = 0; 3 * v < p.positions.size(); ++v) {
          // glTF y-up → the tile's z-up frame → ECEF
          const double x = p.positions[3 * v], y = -p.positions[3 * v + 2], z = p.positions[3 * v + 1];
          const Vec3 e{m[0] * x + m[4] * y + m[8] * z + m[12], m[1] * x + m[5] * y + m[9] * z + m[13], m[2] * x + m[6] * y + m[10] * z + m[14]};
          double lat, lon, h;
          Geocentric::WGS84().Reverse(e.x, e.y, e.z, lat, lon, h);
          const double dh = std::min(std::fabs(h - offset), std::fabs(h - offset - 10));
          ++w.vertices;
          w.base = std::max(w.base, dh);
          double nearest = 1e300;
          for (const auto& c : corners) nearest = std::min(nearest, distance(c, e));
          w.corner = std::max(w.corner, nearest);
        }
      }
      ++w.leaves;
    }
    if (t.contains("children"))
      for (const auto& k : t["children"]) walk(k, m);
  };
  walk(ts["root"], Mat4{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  return w;
}

TEST(Geodesy, A200KmExtentStandsOnTheEllipsoidWithin1Cm) {
  for (double offset : {0.0, 42.5}) {
    const std::string dir = test::fresh_dir("geodesy_200km");
    std::filesystem::create_directories(dir);
    std::vector<Vec3> corners;
    const std::string in = write_extent(dir, corners, offset);
    char extra[64];
    std::snprintf(extra, sizeof extra, " --height-offset %g", offset);
    const auto ran = test::tiler(in + " -o " + dir + "/out --lod1 --no-ground --max-features-per-tile 5" + extra);
    ASSERT_EQ(ran.code, 0) << ran.text;
    const Worst w = measure(dir + "/out", corners, offset);
    EXPECT_GE(w.leaves, 9u);
    EXPECT_LT(w.base, 0.01) << offset;
    EXPECT_LT(w.corner, 0.01) << offset;
    EXPECT_GT(w.vertices, 45u * 8);
  }
}

}  // namespace
}  // namespace merian
