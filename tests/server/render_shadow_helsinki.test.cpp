// Shadow volumes of the real Helsinki tiles (MERIAN_HELSINKI_TILESET: Draco
// glbs with the shadow volumes the reader derives from them, as the server draws them)
// against CPU ground truth over the same decoded building triangles
// (tests/server/shadow_truth.h), for sun elevations 60°, 30°, 10° and 3°, and
// from far away, where depth precision is thinnest.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "offscreen.h"
#include "render_test_util.h"
#include "shadow_bench.h"
#include "shadow_truth.h"
#include "tile_mesh.h"
#include "tileset.h"

namespace merian::render {
namespace {

glm::dvec3 sun_dir(double az, double el) {
  const double a = glm::radians(az), e = glm::radians(el);
  return {std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e)};
}

struct Tiles {
  Tileset tileset;
  std::vector<MeshData> meshes, shadows;  // per node with content (tile frame)
  std::vector<int> nodes;
  std::vector<float> triangles;           // every building triangle, root frame (z up)
};

class HelsinkiShadows : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const char* dir = std::getenv("MERIAN_HELSINKI_TILESET");
    if (!dir || !std::filesystem::exists(std::filesystem::path(dir) / "tileset.json")) return;
    auto ts = load_tileset(dir);
    ASSERT_TRUE(ts.ok()) << ts.errors[0];
    tiles_ = new Tiles{*ts.value, {}, {}, {}, {}};
    for (size_t i = 0; i < tiles_->tileset.nodes.size(); ++i) {
      const TileNode& n = tiles_->tileset.nodes[i];
      if (n.content.empty()) continue;
      auto t = load_tile_meshes(n.content);
      ASSERT_TRUE(t.ok()) << n.content;
      // the casters and the truth's triangles: the tiles whose content casts (a shadow
      // volume). Ground features and terrain cast none; they receive (reference view
      // ground-rails-shadows).
      if (t.value->shadow.indices.empty()) continue;
      const MeshData& m = t.value->mesh;
      const glm::dmat4 model = n.transform * y_up_to_z_up();
      for (uint32_t v : m.indices) {
        const glm::dvec4 p = model * glm::dvec4(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2], 1.0);
        tiles_->triangles.insert(tiles_->triangles.end(), {float(p.x), float(p.y), float(p.z)});
      }
      tiles_->meshes.push_back(std::move(t.value->mesh));
      tiles_->shadows.push_back(std::move(t.value->shadow));
      tiles_->nodes.push_back(int(i));
    }
    auto graph = load_pass_graph(test::source_dir() + "/shaders");
    ASSERT_TRUE(graph.ok()) << graph.errors[0];
    auto made = Offscreen::create(*graph.value);
    ASSERT_TRUE(made.ok()) << made.errors[0];
    gl_ = std::move(*made.value).release();
    truth_ = new test::ShadowTruth(tiles_->triangles);
  }
  static void TearDownTestSuite() {
    delete truth_;
    delete gl_;
    delete tiles_;
    truth_ = nullptr, gl_ = nullptr, tiles_ = nullptr;
  }
  void SetUp() override {
    if (!tiles_) GTEST_SKIP() << "MERIAN_HELSINKI_TILESET not set (scripts/tile-helsinki.sh makes it)";
  }

  struct Shot {
    double iou = 0, rendered = 0, truth = 0;
  };

  // Every tile (no selection: the truth sees every building too), with its volumes.
  static std::vector<Drawable> drawables() {
    std::vector<Drawable> ds;
    for (size_t i = 0; i < tiles_->nodes.size(); ++i) {
      const TileNode& n = tiles_->tileset.nodes[size_t(tiles_->nodes[i])];
      auto mesh = gl_->mesh(n.content, [&] { return Result<MeshData>::success(tiles_->meshes[i]); });
      auto sv = gl_->mesh(n.content + "|shadow", [&] { return Result<MeshData>::success(tiles_->shadows[i]); });
      EXPECT_TRUE(mesh.ok() && sv.ok());
      ds.push_back({*mesh.value, n.transform * y_up_to_z_up(), *sv.value});
    }
    return ds;
  }

  static nlohmann::json style_with_sun(const glm::dvec3& sun) {
    nlohmann::json style = test::style();
    style["light"]["direction"] = {sun.x, sun.y, sun.z};
    return style;
  }

  // Volumes only.
  Shot shoot(const std::string& name, const FrameCamera& cam, const glm::dvec3& sun) {
    nlohmann::json style = style_with_sun(sun);
    style["shadows"] = {{"volumes", 1}, {"ground", 0}};
    EXPECT_TRUE(gl_->bind(cam.width, cam.height).ok());
    auto img = gl_->render(drawables(), cam, style);
    EXPECT_TRUE(img.ok()) << (img.ok() ? "" : img.errors[0]);
    const auto m = gl_->runner().read_float("shadow_mask", 4);
    const auto t = truth_->mask(cam.view, cam.projection, cam.width, cam.height, sun);
    size_t inter = 0, uni = 0, r = 0, tt = 0;
    std::vector<uint8_t> rendered(t.size());
    for (size_t i = 0; i < t.size(); ++i) {
      const bool a = m[4 * i] > 0.5f, b = t[i] != 0;
      rendered[i] = a;
      inter += a && b, uni += a || b, r += a, tt += b;
    }
    Shot s{uni ? double(inter) / double(uni) : 1.0, double(r) / double(t.size()), double(tt) / double(t.size())};
    std::printf("%-22s IoU %.4f  rendered %.3f  truth %.3f\n", name.c_str(), s.iou, s.rendered, s.truth);
    test::dump_shadow_comparison("helsinki-shadow-" + name, rendered, t, *img.value, cam.width, cam.height);
    return s;
  }

  static FrameCamera camera(double lon, double lat, double height, double heading, double pitch, int w, int h) {
    return make_camera(Camera{lon, lat, height, heading, pitch, 45}, tiles_->tileset.root_transform, w, h);
  }

  static Tiles* tiles_;
  static Offscreen* gl_;
  static test::ShadowTruth* truth_;
};
Tiles* HelsinkiShadows::tiles_ = nullptr;
Offscreen* HelsinkiShadows::gl_ = nullptr;
test::ShadowTruth* HelsinkiShadows::truth_ = nullptr;

// Measured (OSMesa llvmpipe, 320×240, 7 tiles, 572 buildings): IoU 0.985, 0.994,
// 0.998, 0.999 for 60°, 30°, 10°, 3°; the misses are shadow borders, 5-13 pixels
// are false shadow. With the volumes extruded to infinity (w = 0) the same shots
// gave 0.40, 0.63, 0.87, 0.96 (lines of false shadow along the light from every
// building); with the near cap pushed along each face's normal, 0.987, 0.990,
// 0.992, 0.992 (about 100 false-shadow dots along slits from the corners).
TEST_F(HelsinkiShadows, IoUForSunElevations) {
  const FrameCamera cam = camera(24.9445, 60.1655, 300, 10, -60, 320, 240);
  for (const auto& [el, bound] : {std::pair{60.0, 0.975}, {30.0, 0.975}, {10.0, 0.975}, {3.0, 0.975}}) {
    const Shot s = shoot("el" + std::to_string(int(el)), cam, sun_dir(290, el));
    EXPECT_GE(s.iou, bound) << "sun elevation " << el;
    EXPECT_GT(s.truth, 0.02) << "sun elevation " << el;
  }
}

// From 700 m up, looking over the whole extract to the horizon: a depth step is
// metres wide at the far end. Measured 0.940 for the buildings alone (0.319 with
// volumes to infinity, 0.904 with per-face near-cap offsets); far away a shadow is a
// few pixels wide, so its borders weigh more. With Helsinki's 734 trees casting too
// (docs/tile-format.md "Trees"), whose shadows are one to three pixels wide here:
// measured 0.915.
TEST_F(HelsinkiShadows, FarAwayOverview) {
  const FrameCamera cam = camera(24.9445, 60.1605, 700, 10, -35, 320, 200);
  const Shot s = shoot("overview", cam, sun_dir(290, 25));
  EXPECT_GE(s.iou, 0.905);
  EXPECT_LT(s.rendered, s.truth * 1.05);  // no false shadow streaks
}

// scripts/bench/shadows.sh: ms per frame and IoU per method (none, ground only,
// volumes, both) on the real tiles, the reference view (tests/e2e/reference_view.mjs)
// at 640×480, as JSON to $MERIAN_SHADOW_BENCH_HELSINKI.
TEST_F(HelsinkiShadows, Benchmark) {
  const char* out = std::getenv("MERIAN_SHADOW_BENCH_HELSINKI");
  if (!out) GTEST_SKIP() << "set MERIAN_SHADOW_BENCH_HELSINKI=<file.json> to run";
  const FrameCamera cam = camera(24.9443, 60.1626, 600, 10, -35, 640, 480);
  nlohmann::json rows = nlohmann::json::array();
  for (double el : {60.0, 30.0, 10.0, 3.0}) {
    const glm::dvec3 sun = sun_dir(290, el);
    const auto truth = truth_->mask(cam.view, cam.projection, cam.width, cam.height, sun);
    ASSERT_TRUE(gl_->bind(cam.width, cam.height).ok());
    const nlohmann::json r = test::shadow_method_rows(*gl_, drawables(), cam, style_with_sun(sun), truth, el, 5);
    ASSERT_FALSE(r.is_null());
    rows.insert(rows.end(), r.begin(), r.end());
  }
  nlohmann::json doc = {{"scene", "Helsinki, 7 tiles, reference view, 640x480, OSMesa llvmpipe"},
                        {"sun_azimuth", 290}, {"rows", rows}};
  std::ofstream(out) << doc.dump(2) << "\n";
}

}  // namespace
}  // namespace merian::render
