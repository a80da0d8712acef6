// Buildings on the terrain, end to end: Monaco (OSM in data/, the SRTM3 DEM
// read in place) tiled with --dem, every building read back from its decoded
// tile in the root frame against the ground; a building on a 30 m cliff and
// one over a DEM's nodata; the terrain tiles in the tileset; no DEM missing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "merian/tile_reader.h"
#include "merian/tiler.h"
#include "run_helpers.h"
#include "test_dem.h"


using namespace merian;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {


// Every content tile of a tileset with its frame's origin in the root frame
// (below the root every transform is a translation).
void content_tiles(const json& tile, Vec3 origin, bool root, std::vector<std::pair<std::string, Vec3>>& out) {
  if (!root && tile.contains("transform")) {
    const auto& m = tile["transform"];
    origin = {origin.x + m[12].get<double>(), origin.y + m[13].get<double>(), origin.z + m[14].get<double>()};
  }
  if (tile.contains("content")) out.emplace_back(tile["content"]["uri"].get<std::string>(), origin);
  if (tile.contains("children"))
    for (const auto& k : tile["children"]) content_tiles(k, origin, false, out);
}

bool inside(const std::vector<Polygon>& fp, double x, double y) {
  for (const auto& p : fp) {
    auto in = [&](const Ring& r) {
      bool c = false;
      for (std::size_t i = 0, n = r.size(), j = n - 1; i < n; j = i++)
        if ((r[i].y > y) != (r[j].y > y) && x < (r[j].x - r[i].x) * (y - r[i].y) / (r[j].y - r[i].y) + r[i].x) c = !c;
      return c;
    };
    if (!in(p.outer)) continue;
    bool hole = false;
    for (const auto& h : p.holes) hole = hole || in(h);
    if (!hole) return true;
  }
  return false;
}

// The lowest ground under a footprint, sampled every `step` metres and at its vertices.
double sampled_lowest(const Ground& g, const std::vector<Polygon>& fp, double step) {
  double lo = 1e300, xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
  for (const auto& p : fp)
    for (const auto& v : p.outer) {
      lo = std::min(lo, ground_height(g, v.x, v.y));
      xlo = std::min(xlo, v.x), xhi = std::max(xhi, v.x), ylo = std::min(ylo, v.y), yhi = std::max(yhi, v.y);
    }
  for (double y = ylo; y <= yhi; y += step)
    for (double x = xlo; x <= xhi; x += step)
      if (inside(fp, x, y)) lo = std::min(lo, ground_height(g, x, y));
  return lo;
}

struct BuildingSpan {
  double bottom = 1e300, top = -1e300;
  std::vector<Vec3> bottom_vertices;  // root frame
};

// Per source id: the lowest and highest z of its decoded triangles and the
// vertices at its bottom, in the root frame.
std::map<std::string, BuildingSpan> spans(const std::string& dir) {
  std::ifstream ts(dir + "/tileset.json");
  const json tileset = json::parse(ts);
  std::vector<std::pair<std::string, Vec3>> tiles;
  content_tiles(tileset["root"], {}, true, tiles);
  std::map<std::string, BuildingSpan> out;
  for (const auto& [uri, o] : tiles) {
    if (uri.rfind("tiles/", 0) != 0) continue;
    if (uri.rfind("tiles/trees/", 0) == 0) continue;  // trees stand on the ground too, but are no buildings
    auto t = read_glb_file(dir + "/" + uri);
    EXPECT_TRUE(t.ok()) << uri;
    if (!t.ok()) continue;
    const DecodedPrimitive& p = t.value->primitives[0];
    const auto& ids = t.value->properties["properties"]["source_id"];
    for (std::size_t v = 0; v < p.feature_ids.size(); ++v) {
      // a building's own surfaces (ground cap, wall, roof); ground features (streets,
      // water, …) carry their class as the surface tag and are no building
      if (!p.surfaces.empty() && p.surfaces[v] > static_cast<uint8_t>(Surface::roof)) continue;
      BuildingSpan& s = out[ids[p.feature_ids[v]].get<std::string>()];
      const Vec3 q{o.x + p.positions[3 * v], o.y - p.positions[3 * v + 2], o.z + p.positions[3 * v + 1]};
      s.top = std::max(s.top, q.z);
      if (q.z < s.bottom - 0.01) s.bottom_vertices.clear();
      if (q.z <= s.bottom + 0.01) s.bottom_vertices.push_back(q);
      s.bottom = std::min(s.bottom, q.z);
    }
  }
  return out;
}

// Two 20 m square buildings side by side (GeoJSON), 12 m tall, at (lon0, lat0).
std::string two_buildings(const std::string& path, double lon0, double lat0) {
  const double dlon = 20 / (111320 * std::cos(lat0 * M_PI / 180)), dlat = 20 / 110574.0;
  auto square = [&](const char* id, double lon) {
    json ring = json::array({{lon, lat0}, {lon + dlon, lat0}, {lon + dlon, lat0 + dlat}, {lon, lat0 + dlat}, {lon, lat0}});
    return json{{"type", "Feature"}, {"id", id}, {"properties", {{"height", 12}}},
                {"geometry", {{"type", "Polygon"}, {"coordinates", json::array({ring})}}}};
  };
  json fc = {{"type", "FeatureCollection"}, {"features", json::array({square("a", lon0), square("b", lon0 + 3 * dlon)})}};
  std::ofstream(path) << fc.dump();
  return path;
}

}  // namespace

TEST(BuildingsOnTerrain, MonacoBasesFollowTheDem) {
  const std::string dem = test::shared_data("dem/monaco_srtm3.tif");
  if (!fs::exists(dem)) GTEST_SKIP() << dem << " is absent (../shared/data): Monaco on its terrain is not tested";
  TilerOptions opt;
  opt.inputs = {MERIAN_TEST_DATA "/../../data/osm/monaco.osm.gz"};
  opt.dem.files = {dem};
  opt.output = test::fresh_dir("monaco_dem");
  auto run = run_tiler(opt);
  ASSERT_TRUE(run.ok()) << (run.errors.empty() ? "" : run.errors.front());
  auto prep = prepare(opt);  // the same stages again: the ground and footprints the run had
  ASSERT_TRUE(prep.ok());
  const Ground& g = prep.value->ground;
  ASSERT_FALSE(g.flat());
  std::map<std::string, const Building*> by_id;
  for (const auto& b : prep.value->buildings) by_id[b.source_id] = &b;

  const auto got = spans(opt.output);
  std::size_t checked = 0, above = 0, below = 0, on_slope = 0;
  double worst_above = 0, worst_below = 0;
  for (const auto& [id, s] : got) {
    const Building& b = *by_id.at(id);
    if (s.bottom_vertices.empty() || b.footprint.empty()) continue;
    ++checked;
    const double base = s.bottom - b.min_height;  // where its walls would start with min_height 0
    // no wall base above the terrain under it (parts lifted by min_height aside)
    if (b.min_height == 0)
      for (const Vec3& v : s.bottom_vertices) {
        const double d = v.z - ground_height(g, v.x, v.y);
        worst_above = std::max(worst_above, d);
        if (d > 0.5) ++above;
      }
    // none starting more than 0.5 m below the lowest terrain under its footprint
    const double lowest = sampled_lowest(g, b.footprint, 1.0);
    worst_below = std::max(worst_below, lowest - base);
    if (base < lowest - 0.5) ++below;
    if (ground_range(g, b.footprint).hi - lowest > 3) ++on_slope;
  }
  EXPECT_GT(checked, 900u);
  EXPECT_EQ(above, 0u) << "worst " << worst_above << " m above the terrain";
  EXPECT_EQ(below, 0u) << "worst " << worst_below << " m below the lowest terrain";
  EXPECT_GT(on_slope, 100u);  // Monaco is steep: the test sees real slopes
  RecordProperty("buildings_checked", int(checked));
  RecordProperty("worst_above_cm", int(std::round(worst_above * 100)));
  RecordProperty("worst_below_cm", int(std::round(worst_below * 100)));

  // the terrain is in the same tileset, its tiles readable, errors in the report
  const auto report = json::parse(std::ifstream(opt.output + "/report.json"));
  ASSERT_TRUE(report.contains("terrain"));
  EXPECT_GT(report["terrain"]["terrain_tiles"].get<int>(), 0);
  EXPECT_LE(report["terrain"]["terrain_max_error"].get<double>(), opt.terrain.error + 1e-3);
  std::ifstream ts(opt.output + "/tileset.json");
  std::vector<std::pair<std::string, Vec3>> tiles;
  content_tiles(json::parse(ts)["root"], {}, true, tiles);
  std::size_t terrain = 0;
  for (const auto& [uri, o] : tiles)
    if (uri.rfind("terrain/", 0) == 0) {
      ++terrain;
      EXPECT_TRUE(read_glb_file(opt.output + "/" + uri).ok()) << uri;
    }
  EXPECT_EQ(terrain, report["terrain"]["terrain_tiles"].get<std::size_t>());
}

TEST(BuildingsOnTerrain, CliffAndNodata) {
  const std::string dir = test::fresh_dir("cliff_src");
  fs::create_directories(dir);
  const double lon0 = 7.42, lat0 = 43.735;
  const double dlon = 20 / (111320 * std::cos(lat0 * M_PI / 180));
  // building a spans a 30 m cliff (the step half-way across it); building b stands over nodata
  const double cliff = lon0 + 10 / (111320 * std::cos(lat0 * M_PI / 180));
  const double hole = lon0 + 3.5 * dlon;
  const std::string dem = test::write_test_dem(dir + "/cliff.tif", 4326, lon0 - 0.01, lat0 + 0.01, 0.00005, 400, 400, [&](double lon, double lat) {
    if (std::fabs(lon - hole) < 0.0004 && std::fabs(lat - lat0) < 0.0004) return double(NAN);
    return 100.0 + (lon > cliff ? 30.0 : 0.0);
  }, -32768.0f);
  TilerOptions opt;
  opt.inputs = {two_buildings(dir + "/two.geojson", lon0, lat0)};
  opt.dem.files = {dem};
  opt.output = test::fresh_dir("cliff_out");
  auto run = run_tiler(opt);
  ASSERT_TRUE(run.ok()) << (run.errors.empty() ? "" : run.errors.front());
  const auto got = spans(opt.output);
  ASSERT_EQ(got.size(), 2u);
  // a: walls reach down to the foot of the cliff, the top is 12 m above that
  const BuildingSpan& a = got.at("a");
  EXPECT_NEAR(a.bottom, 100, 0.6);
  EXPECT_NEAR(a.top, a.bottom + 12, 0.01);
  // b: the filled ground under it (the cliff's top all around the hole), reported
  const BuildingSpan& b = got.at("b");
  EXPECT_NEAR(b.bottom, 130, 0.6);
  const auto report = json::parse(std::ifstream(opt.output + "/report.json"));
  EXPECT_EQ(report["fallbacks"].value("ground_without_dem_data", 0), 1) << report["fallbacks"].dump();
}

TEST(BuildingsOnTerrain, MissingDemIsAnErrorNamingIt) {
  TilerOptions opt;
  opt.inputs = {two_buildings(test::fresh_dir("missing_src.geojson"), 7.42, 43.735)};
  opt.dem.files = {"/nonexistent/dem.hgt"};
  opt.output = test::fresh_dir("missing_out");
  auto run = run_tiler(opt);
  ASSERT_FALSE(run.ok());
  EXPECT_NE(run.errors.front().find("/nonexistent/dem.hgt"), std::string::npos) << run.errors.front();
  EXPECT_FALSE(fs::exists(opt.output));
}
