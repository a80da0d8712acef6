// read_dem (src/io/read_dem.cpp): the ground from GDAL rasters — the same
// surface from DEMs in two CRSs, partial cover, nodata, missing and
// non-raster files, and the real Monaco SRTM3 crop (read in place).
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <unistd.h>

#include "merian/pipeline.h"
#include "test_dem.h"


using namespace merian;
namespace fs = std::filesystem;

namespace {

constexpr double kLon0 = 7.42, kLat0 = 43.735;

// A smooth relief in degrees, so that every CRS samples the same surface.
double relief(double lon, double lat) { return 50 + 3000 * (lon - kLon0) + 5000 * (lat - kLat0); }

Frame monaco_frame() {
  SourceData d;
  SourceBuilding b;
  b.outers = {{{kLon0 - 0.001, kLat0 - 0.001}, {kLon0 + 0.001, kLat0 - 0.001}, {kLon0 + 0.001, kLat0 + 0.001}}};
  d.buildings.push_back(b);
  d.buildings.push_back(b);
  d.buildings[1].outers[0][2] = {kLon0 - 0.001, kLat0 + 0.001};
  return make_frame(d);  // origin at the box centre (kLon0, kLat0)
}

Box extent(double r) {
  Box b;
  b.add(Vec3{-r, -r, 0});
  b.add(Vec3{r, r, 0});
  return b;
}

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("merian_dem_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// A DEM in the test's temp dir.
template <class F>
std::string write_tif(const std::string& name, int epsg, double x0, double y0, double px, int w, int h, F value) {
  return test::write_test_dem((temp_dir() / name).string(), epsg, x0, y0, px, w, h, value);
}

std::string geographic_dem(const std::string& name, double west, double east) {
  const double px = 0.0005;
  return write_tif(name, 4326, west, kLat0 + 0.02, px, int(std::round((east - west) / px)), int(0.04 / px),
                   [](double lon, double lat) { return relief(lon, lat); });
}

}  // namespace

TEST(Dem, TheSameSurfaceFromTwoCrs) {
  const Frame f = monaco_frame();
  const std::string wgs = geographic_dem("wgs84.tif", kLon0 - 0.03, kLon0 + 0.03);
  // UTM 32N: pixel centres back to lon/lat, the same relief
  OGRSpatialReference utm, geo;
  utm.importFromEPSG(32632), geo.SetWellKnownGeogCS("WGS84");
  utm.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER), geo.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> to_geo(OGRCreateCoordinateTransformation(&utm, &geo));
  std::unique_ptr<OGRCoordinateTransformation> to_utm(OGRCreateCoordinateTransformation(&geo, &utm));
  double E = kLon0, N = kLat0;
  ASSERT_TRUE(to_utm->Transform(1, &E, &N));
  const std::string utm_path = write_tif("utm.tif", 32632, std::floor(E) - 1500, std::floor(N) + 1500, 25, 120, 120,
                                         [&](double x, double y) {
                                           to_geo->Transform(1, &x, &y);
                                           return relief(x, y);
                                         });
  DemOptions o;
  o.spacing = 20;
  o.files = {wgs};
  auto a = read_dem(o, f, extent(500));
  o.files = {utm_path};
  auto b = read_dem(o, f, extent(500));
  ASSERT_TRUE(a.ok()) << a.errors.front();
  ASSERT_TRUE(b.ok()) << b.errors.front();
  const Ground& ga = *a.value;
  const Ground& gb = *b.value;
  ASSERT_EQ(ga.nx, gb.nx);
  ASSERT_EQ(ga.nx, 61);  // (1000 + 2 × 100) / 20 + 1
  EXPECT_NEAR(ground_height(ga, 0, 0), 50, 0.05);  // the origin is (kLon0, kLat0)
  double worst = 0;
  for (std::size_t k = 0; k < ga.heights.size(); ++k) worst = std::max(worst, double(std::fabs(ga.heights[k] - gb.heights[k])));
  EXPECT_LT(worst, 0.05);
  EXPECT_TRUE(ground_has_data(ga, 300, -200));
  EXPECT_TRUE(ground_has_data(gb, 300, -200));
  // and the relief really varies (a constant would pass the comparison)
  EXPECT_GT(ground_height(ga, 500, 0) - ground_height(ga, -500, 0), 30);
}

TEST(Dem, PartialCoverAndNodataAreFilledAndNotMeasured) {
  const Frame f = monaco_frame();
  // the west half only, with a nodata square around (-200 m, 0)
  const double hole_lon = kLon0 - 200 / (111320 * std::cos(kLat0 * M_PI / 180));
  const std::string path = write_tif("west.tif", 4326, kLon0 - 0.03, kLat0 + 0.02, 0.0005, 60, 80, [&](double lon, double lat) {
    if (std::fabs(lon - hole_lon) < 0.0008 && std::fabs(lat - kLat0) < 0.0008) return double(NAN);
    return relief(lon, lat);
  });
  DemOptions o;
  o.spacing = 20;
  o.files = {path};
  auto r = read_dem(o, f, extent(500));
  ASSERT_TRUE(r.ok()) << r.errors.front();
  const Ground& g = *r.value;
  ASSERT_FALSE(g.flat());
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("filled"), std::string::npos) << r.warnings.back();
  EXPECT_TRUE(ground_has_data(g, -400, 100));
  EXPECT_FALSE(ground_has_data(g, 300, 0));   // east of the DEM
  EXPECT_FALSE(ground_has_data(g, -200, 0));  // in the hole
  // the hole takes the heights around it; the east continues from the DEM's edge
  // (within half the relief's span across the hole: 3000 + 5000 m per degree over 0.0016°)
  EXPECT_NEAR(ground_height(g, -200, 0), relief(hole_lon, kLat0), 6.4);
  EXPECT_NEAR(ground_height(g, 400, 0), ground_height(g, 20, 0), 3);
  const GroundRange under_hole = ground_range(g, {{{{-215, -15}, {-185, -15}, {-185, 15}, {-215, 15}}, {}}});
  EXPECT_FALSE(under_hole.measured);
  EXPECT_TRUE(std::isfinite(under_hole.lo));
}

TEST(Dem, MissingAndNonRasterFilesAreErrorsNamingThem) {
  const Frame f = monaco_frame();
  DemOptions o;
  o.files = {"/nonexistent/merian/dem.tif"};
  auto r = read_dem(o, f, extent(100));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors.front().find("/nonexistent/merian/dem.tif"), std::string::npos) << r.errors.front();
  const fs::path text = temp_dir() / "not_a_raster.tif";
  std::ofstream(text) << "height 12\n";
  o.files = {text.string()};
  r = read_dem(o, f, extent(100));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors.front().find("not_a_raster.tif"), std::string::npos) << r.errors.front();
}

TEST(Dem, ADemElsewhereGivesThePlaneWithAWarning) {
  const Frame f = monaco_frame();
  DemOptions o;
  o.files = {write_tif("elsewhere.tif", 4326, 24.9, 60.2, 0.001, 20, 20, [](double, double) { return 10.0; })};
  auto r = read_dem(o, f, extent(300));
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.value->flat());
  ASSERT_GE(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings.front().find("covers none"), std::string::npos);
  EXPECT_NE(r.warnings.back().find("plane"), std::string::npos);
}

TEST(Dem, MonacoSrtm3) {
  const std::string path = test::shared_data("dem/monaco_srtm3.tif");
  if (!fs::exists(path)) GTEST_SKIP() << path << " is absent (../shared/data): the Monaco DEM test is skipped";
  const Frame f = monaco_frame();
  DemOptions o;
  o.files = {path};
  auto r = read_dem(o, f, extent(1500));
  ASSERT_TRUE(r.ok()) << r.errors.front();
  const Ground& g = *r.value;
  // 3 arc-seconds: about 67 m east-west at 43.7° N
  EXPECT_NEAR(g.spacing, 67, 5);
  const auto [lo, hi] = std::minmax_element(g.heights.begin(), g.heights.end());
  EXPECT_GT(*hi, 100);  // a steep city
  EXPECT_LT(*hi, 810);  // the crop's highest point is 803 m
  EXPECT_GT(*lo, -20);
  // the grid reaches the sea south-east: a good part of it lies within 2 m of sea level
  EXPECT_GT(std::count_if(g.heights.begin(), g.heights.end(), [](float h) { return std::fabs(h) < 2; }), long(g.heights.size() / 10));
}
