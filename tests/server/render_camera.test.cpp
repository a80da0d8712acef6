// Camera math and tile selection of docs/rendering.md.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "camera.h"
#include "tileset.h"

namespace merian::render {
namespace {

TEST(RenderCamera, GeodeticToEcefOnTheEquatorAndPole) {
  glm::dvec3 e = geodetic_to_ecef(0, 0, 0);
  EXPECT_NEAR(e.x, 6378137.0, 1e-6);
  EXPECT_NEAR(e.y, 0, 1e-6);
  glm::dvec3 p = geodetic_to_ecef(0, 90, 100);
  EXPECT_NEAR(p.z, 6356752.314245 + 100, 1e-4);
}

TEST(RenderCamera, InvertRigid) {
  glm::dmat4 m(0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1);
  glm::dmat4 i = invert_rigid(m) * m;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(i[c][r], c == r ? 1 : 0, 1e-12);
}

TEST(RenderCamera, ForwardMapsToMinusZAndNearFar) {
  FrameCamera c = camera_at({0, 0, 3000}, 90, -30, 45, 200, 100);  // heading east
  glm::dvec4 ahead = c.view * glm::dvec4(c.eye + c.forward * 10.0, 1);
  EXPECT_NEAR(ahead.x, 0, 1e-9);
  EXPECT_NEAR(ahead.y, 0, 1e-9);
  EXPECT_NEAR(ahead.z, -10, 1e-9);
  EXPECT_GT(c.forward.x, 0.8);
  EXPECT_DOUBLE_EQ(c.near, 3.0);
  EXPECT_DOUBLE_EQ(c.far, 3e5);
  // Straight down keeps heading as the picture's up direction.
  FrameCamera d = camera_at({0, 0, 500}, 0, -90, 45, 100, 100);
  glm::dvec4 north = d.view * glm::dvec4(0, 100, 0, 1);
  EXPECT_GT(north.y, 0);
}

TEST(RenderCamera, YUpToZUp) {
  glm::dvec4 v = y_up_to_z_up() * glm::dvec4(1, 2, 3, 1);  // glTF (east, up, -north)
  EXPECT_EQ(v, glm::dvec4(1, -3, 2, 1));
}

TEST(RenderCamera, BboxCameraSeesTheBox) {
  // Root frame at lon 25, lat 60 (ENU → ECEF).
  const double lon = glm::radians(25.0), lat = glm::radians(60.0);
  const glm::dvec3 o = geodetic_to_ecef(25, 60, 0);
  const glm::dvec3 east(-std::sin(lon), std::cos(lon), 0);
  const glm::dvec3 north(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat));
  const glm::dvec3 up = glm::cross(east, north);
  glm::dmat4 root(glm::dvec4(east, 0), glm::dvec4(north, 0), glm::dvec4(up, 0), glm::dvec4(o, 1));
  const double bbox[4] = {24.99, 59.995, 25.01, 60.005};
  FrameCamera c = make_bbox_camera(bbox, 45, root, 512, 512);
  EXPECT_NEAR(c.eye.x, 0, 1.0);
  EXPECT_LT(c.eye.y, -500);
  EXPECT_GT(c.eye.z, 500);
  glm::dvec4 centre = c.projection * c.view * glm::dvec4(0, 0, 0, 1);
  EXPECT_NEAR(centre.x / centre.w, 0, 0.02);
  EXPECT_NEAR(centre.y / centre.w, 0, 0.02);
}

TEST(RenderCamera, BboxCameraAimsAtTheTerrain) {
  // the same root frame and bbox over a ground 150 m high under the centre (sloping
  // 10 m per 100 m east, so the aim comes from the height at the centre, not a mean)
  const double lon = glm::radians(25.0), lat = glm::radians(60.0);
  const glm::dvec3 o = geodetic_to_ecef(25, 60, 0);
  const glm::dvec3 east(-std::sin(lon), std::cos(lon), 0);
  const glm::dvec3 north(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat));
  const glm::dvec3 up = glm::cross(east, north);
  glm::dmat4 root(glm::dvec4(east, 0), glm::dvec4(north, 0), glm::dvec4(up, 0), glm::dvec4(o, 1));
  merian::Ground g;
  g.x0 = -1000, g.y0 = -1000, g.spacing = 100, g.nx = 21, g.ny = 21;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) g.heights.push_back(float(150 + 10 * (i - 10)));
  g.measured.assign(g.heights.size(), 1);
  const double bbox[4] = {24.99, 59.995, 25.01, 60.005};
  const FrameCamera flat = make_bbox_camera(bbox, 45, root, 512, 512);
  const FrameCamera c = make_bbox_camera(bbox, 45, root, 512, 512, &g);
  EXPECT_NEAR(c.eye.z - flat.eye.z, 150, 0.01);
  EXPECT_NEAR(c.eye.y, flat.eye.y, 0.01);
  // the view's centre is the ground under the bbox centre, not height 0
  glm::dvec4 aim = c.projection * c.view * glm::dvec4(0, 0, 150, 1);
  EXPECT_NEAR(aim.x / aim.w, 0, 0.02);
  EXPECT_NEAR(aim.y / aim.w, 0, 0.02);
  glm::dvec4 zero = c.projection * c.view * glm::dvec4(0, 0, 0, 1);
  EXPECT_LT(zero.y / zero.w, -0.1);  // height 0 lies well below the middle of the picture
}

class RenderTileset : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("merian_render_ts_" + std::to_string(::getpid()));
  void SetUp() override {
    std::filesystem::create_directories(dir);
    // Root 2 km square, error 30 m; two leaves 1 km apart with translations.
    std::ofstream(dir / "tileset.json") << R"({
      "asset": {"version": "1.1"}, "geometricError": 30,
      "root": {"transform": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1], "refine": "ADD",
        "geometricError": 30, "boundingVolume": {"box": [0,0,25, 1000,0,0, 0,1000,0, 0,0,25]},
        "children": [
          {"transform": [1,0,0,0, 0,1,0,0, 0,0,1,0, -500,0,0,1], "geometricError": 0,
           "boundingVolume": {"box": [0,0,25, 500,0,0, 0,1000,0, 0,0,25]}, "content": {"uri": "tiles/1/0/0.glb"}},
          {"transform": [1,0,0,0, 0,1,0,0, 0,0,1,0, 500,0,0,1], "geometricError": 0,
           "boundingVolume": {"box": [0,0,25, 500,0,0, 0,1000,0, 0,0,25]}, "content": {"uri": "tiles/1/1/0.glb"}}
        ]}})";
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
};

TEST_F(RenderTileset, LoadsTransformsAndBoxes) {
  auto ts = load_tileset(dir.string());
  ASSERT_TRUE(ts.ok()) << ts.errors[0];
  ASSERT_EQ(ts.value->nodes.size(), 3u);
  EXPECT_NEAR(ts.value->nodes[1].centre.x, -500, 1e-9);
  EXPECT_NEAR(ts.value->nodes[2].centre.x, 500, 1e-9);
  EXPECT_EQ(ts.value->nodes[2].content, dir.string() + "/tiles/1/1/0.glb");
  EXPECT_DOUBLE_EQ(box_distance(ts.value->nodes[2], {500, 0, 10}), 0);
  EXPECT_NEAR(box_distance(ts.value->nodes[2], {500, 0, 150}), 100, 1e-9);
}

TEST_F(RenderTileset, RefinesBySseAndCullsByFrustum) {
  auto ts = load_tileset(dir.string());
  ASSERT_TRUE(ts.ok());
  // Close, looking east at the right half: root refined, left leaf behind the camera.
  FrameCamera near_east = camera_at({100, 0, 200}, 90, -30, 45, 512, 512);
  EXPECT_EQ(select_tiles(*ts.value, near_east, 16).selected, std::vector<int>{2});
  // Very far away: sse = 30 * 512 / (2 d tan 22.5°) < 16 → root not refined, nothing drawn.
  FrameCamera far = camera_at({0, -200000, 100000}, 0, -26.5, 45, 512, 512);
  EXPECT_TRUE(select_tiles(*ts.value, far, 16).selected.empty());
  // Straight down from above the middle: both.
  FrameCamera above = camera_at({0, 0, 800}, 0, -90, 45, 512, 512);
  EXPECT_EQ(select_tiles(*ts.value, above, 16).selected, (std::vector<int>{1, 2}));
}

TEST(RenderTilesetGround, ReadsMerianGroundAndNamesWhatIsWrong) {
  auto dir = std::filesystem::temp_directory_path() / ("merian_render_ground_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string root = R"("root": {"geometricError": 1, "boundingVolume": {"box": [0,0,0,1,0,0,0,1,0,0,0,1]}})";
  std::ofstream(dir / "tileset.json") << "{" << root << R"(, "extras": {"merian_ground": {"x0": -10, "y0": -10, "spacing": 10,
                                           "nx": 3, "ny": 2, "heights": [1, 2, 3, 4, 5, 6]}}})";
  auto ts = load_tileset(dir.string());
  ASSERT_TRUE(ts.ok()) << ts.errors[0];
  EXPECT_FALSE(ts.value->ground.flat());
  EXPECT_DOUBLE_EQ(merian::ground_height(ts.value->ground, 5, 0), 5.5);  // bilinear, as the tiler's
  std::ofstream(dir / "tileset.json") << "{" << root << "}";
  EXPECT_TRUE(load_tileset(dir.string()).value->ground.flat());
  for (const char* bad : {R"({"x0": 0, "y0": 0, "spacing": 0, "nx": 1, "ny": 1, "heights": [0]})",
                          R"({"x0": 0, "y0": 0, "spacing": 1, "nx": 2, "ny": 2, "heights": [0, 1, 2]})",
                          R"({"x0": "a", "y0": 0, "spacing": 1, "nx": 1, "ny": 1, "heights": [0]})"}) {
    std::ofstream(dir / "tileset.json") << "{" << root << R"(, "extras": {"merian_ground": )" << bad << "}}";
    auto r = load_tileset(dir.string());
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.errors.at(0).find("merian_ground"), std::string::npos) << r.errors[0];
  }
  std::filesystem::remove_all(dir);
}

TEST(RenderTilesetErrors, MissingAndBroken) {
  EXPECT_FALSE(load_tileset("/nonexistent/dir").ok());
  auto dir = std::filesystem::temp_directory_path() / ("merian_render_bad_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "tileset.json") << R"({"root": {"geometricError": 1, "boundingVolume": {"sphere": [0,0,0,1]}}})";
  auto r = load_tileset(dir.string());
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.errors.at(0).find("boundingVolume"), std::string::npos);
  for (const char* uri : {"../secret.glb", "/etc/passwd", "tiles/../../x.glb", "http://example.invalid/a.glb", "sub/tileset.json"}) {
    std::ofstream(dir / "tileset.json") << R"({"root": {"geometricError": 1, "boundingVolume": {"box": [0,0,0,1,0,0,0,1,0,0,0,1]},
                                             "content": {"uri": ")" << uri << R"("}}})";
    auto bad = load_tileset(dir.string());
    ASSERT_FALSE(bad.ok()) << uri;
    EXPECT_NE(bad.errors.at(0).find("content.uri"), std::string::npos) << bad.errors[0];
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace merian::render
