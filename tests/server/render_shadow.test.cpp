// Shadows drawn by OSMesa through the real pass graph (shaders/passes.json)
// against CPU ground truth (tests/server/shadow_truth.h: rays to the sun,
// CGAL AABB tree over the same triangles): IoU of the shadow mask for sun
// elevations 60°, 30°, 10°, 3°, the camera inside a shadow volume, the sun
// parallel to walls, and an open volume (a caster with a missing face) that
// must not flood the picture.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <tuple>

#include "merian/shadow_volume.h"
#include "offscreen.h"
#include "render_test_util.h"
#include "shadow_bench.h"
#include "shadow_truth.h"

namespace merian::render {
namespace {

glm::dvec3 sun_dir(double az, double el) {
  const double a = glm::radians(az), e = glm::radians(el);
  return {std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e)};
}

MeshData shadow_of(const MeshData& m) {
  Mesh in;
  in.positions = m.positions;
  in.normals = m.normals;
  for (float f : m.feature_ids) in.feature_ids.push_back(uint32_t(f));
  in.indices = m.indices;
  Mesh out;
  derive_shadow_volumes(in, {}, out);
  MeshData s;
  s.positions = out.positions;
  s.normals = out.normals;
  for (uint32_t f : out.feature_ids) s.feature_ids.push_back(float(f));
  s.indices = out.indices;
  return s;
}

void append(MeshData& a, const MeshData& b) {
  const uint32_t base = uint32_t(a.positions.size() / 3);
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
  a.feature_ids.insert(a.feature_ids.end(), b.feature_ids.begin(), b.feature_ids.end());
  for (uint32_t i : b.indices) a.indices.push_back(base + i);
}

// Three boxes of 20, 35 and 10 m.
MeshData city() {
  MeshData m = test::box({-10, -10, 0}, {10, 10, 20}, 0);
  append(m, test::box({25, -5, 0}, {35, 5, 35}, 1));
  append(m, test::box({-30, 20, 0}, {-20, 28, 10}, 2));
  return m;
}

std::vector<float> triangles(const MeshData& m) {
  std::vector<float> t;
  for (uint32_t i : m.indices) t.insert(t.end(), &m.positions[3 * i], &m.positions[3 * i] + 3);
  return t;
}

struct Shot {
  std::vector<uint8_t> mask, truth, ground;
  double iou = 0, rendered_fraction = 0, truth_fraction = 0;
};

class ShadowScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto graph = load_pass_graph(test::source_dir() + "/shaders");
    ASSERT_TRUE(graph.ok()) << graph.errors[0];
    auto made = Offscreen::create(*graph.value);
    ASSERT_TRUE(made.ok()) << made.errors[0];
    gl_ = std::move(*made.value).release();
  }
  static void TearDownTestSuite() {
    delete gl_;
    gl_ = nullptr;
  }

  // Renders `scene` with volumes only and compares the shadow mask with the truth.
  Shot shoot(const std::string& name, const MeshData& scene, const MeshData& volume, const FrameCamera& cam,
             const glm::dvec3& sun) {
    Shot s;
    nlohmann::json style = test::style();
    style["light"]["direction"] = {sun.x, sun.y, sun.z};
    style["shadows"] = {{"volumes", 1}, {"ground", 0}};
    EXPECT_TRUE(gl_->bind(cam.width, cam.height).ok());
    auto mesh = gl_->mesh(name + "/mesh", [&] { return Result<MeshData>::success(scene); });
    auto sv = gl_->mesh(name + "/shadow", [&] { return Result<MeshData>::success(volume); });
    EXPECT_TRUE(mesh.ok() && sv.ok());
    auto img = gl_->render({{*mesh.value, glm::dmat4(1.0), *sv.value}}, cam, style);
    EXPECT_TRUE(img.ok()) << (img.ok() ? "" : img.errors[0]);
    const auto m = gl_->runner().read_float("shadow_mask", 4);
    s.mask.resize(m.size() / 4);
    for (size_t i = 0; i < s.mask.size(); ++i) s.mask[i] = m[4 * i] > 0.5f;
    test::ShadowTruth truth(triangles(scene));
    s.truth = truth.mask(cam.view, cam.projection, cam.width, cam.height, sun, &s.ground);
    size_t inter = 0, uni = 0, r = 0, t = 0;
    for (size_t i = 0; i < s.mask.size(); ++i) {
      inter += s.mask[i] && s.truth[i];
      uni += s.mask[i] || s.truth[i];
      r += s.mask[i];
      t += s.truth[i];
    }
    s.iou = uni ? double(inter) / double(uni) : 1.0;
    s.rendered_fraction = double(r) / double(s.mask.size());
    s.truth_fraction = double(t) / double(s.mask.size());
    std::printf("%-24s IoU %.4f  rendered %.3f  truth %.3f\n", name.c_str(), s.iou, s.rendered_fraction,
                s.truth_fraction);
    test::dump_shadow_comparison("shadow-" + name, s.mask, s.truth, *img.value, cam.width, cam.height);
    return s;
  }

  static FrameCamera oblique(int w = 256, int h = 256) {
    const glm::dvec3 target(0, 5, 0), eye(-75, -90, 95);
    const glm::dvec3 d = target - eye;
    return camera_at(eye, glm::degrees(std::atan2(d.x, d.y)), glm::degrees(std::atan2(d.z, std::hypot(d.x, d.y))),
                     45, w, h);
  }

  static Offscreen* gl_;
};
Offscreen* ShadowScene::gl_ = nullptr;

// Bounds from measurements on this scene at 256×256 (printed IoUs, OSMesa
// llvmpipe): 0.997, 0.999, 0.9998, 0.9996 for 60°, 30°, 10°, 3° (volumes ending
// below the ground, near cap pushed along the view ray; 0.988-0.998 when they went
// to infinity). The misses are
// pixels along shadow borders (the mask and the ray at the pixel centre differ
// by at most a pixel) and the lit caps' inward bias (2 cm + depth steps).
TEST_F(ShadowScene, IoUForSunElevations) {
  const MeshData scene = city();
  const MeshData volume = shadow_of(scene);
  const std::pair<double, double> cases[] = {{60, 0.99}, {30, 0.99}, {10, 0.99}, {3, 0.99}};
  for (const auto& [el, bound] : cases) {
    // sun from the east-north-east: shadows fall towards the camera (south-west)
    const Shot s = shoot("el" + std::to_string(int(el)), scene, volume, oblique(), sun_dir(60, el));
    EXPECT_GE(s.iou, bound) << "sun elevation " << el;
    EXPECT_GT(s.truth_fraction, 0.01);
  }
}

TEST_F(ShadowScene, CameraInsideAShadowVolume) {
  const MeshData scene = city();
  const MeshData volume = shadow_of(scene);
  const glm::dvec3 sun = sun_dir(210, 30);
  // 15 m down-shadow of the 35 m box, 5 m up: the ray to the sun hits the box
  const glm::dvec3 eye(37.5, 13, 5);
  const FrameCamera cam = camera_at(eye, 30, -20, 60, 256, 256);
  const Shot s = shoot("inside", scene, volume, cam, sun);
  EXPECT_GT(s.truth_fraction, 0.2);  // the camera really is in shadow: the ground near it is dark
  EXPECT_GE(s.iou, 0.995);  // measured 0.9999
}

TEST_F(ShadowScene, SunParallelToWalls) {
  const MeshData scene = city();
  const MeshData volume = shadow_of(scene);
  for (double az : {270.0, 180.0}) {  // light along x (walls facing ±y), then along y
    const Shot s = shoot("parallel" + std::to_string(int(az)), scene, volume, oblique(), sun_dir(az, 25));
    EXPECT_GE(s.iou, 0.99) << "azimuth " << az;  // measured 0.998, 0.999
  }
}

TEST_F(ShadowScene, OpenVolumeDoesNotFloodThePicture) {
  MeshData scene = test::box({-10, -10, 0}, {10, 10, 20}, 0);
  MeshData volume = shadow_of(scene);
  // the tiler leaves such casters out; a renderer given one anyway must stay local:
  // drop the top cap's two triangles (the first caps of the +z face)
  MeshData open = volume;
  size_t dropped = 0;
  for (size_t t = 0; t < open.indices.size() && dropped < 2;) {
    const uint32_t v = open.indices[t];
    if (open.normals[3 * v + 2] > 0.9f && open.positions[3 * v + 2] > 19.f) {
      open.indices.erase(open.indices.begin() + long(t), open.indices.begin() + long(t) + 3);
      ++dropped;
    } else {
      t += 3;
    }
  }
  ASSERT_EQ(dropped, 2u);
  const Shot s = shoot("open", scene, open, oblique(), sun_dir(210, 40));
  // wrong inside the hole's footprint at most: never the whole screen
  EXPECT_LT(s.rendered_fraction, s.truth_fraction + 0.1);
  EXPECT_LT(s.rendered_fraction, 0.5);
  Mesh in;
  in.positions = scene.positions;
  in.normals = scene.normals;
  in.feature_ids.assign(scene.feature_ids.size(), 0);
  in.indices.assign(scene.indices.begin() + 6, scene.indices.end());
  Mesh out;
  EXPECT_EQ(derive_shadow_volumes(in, {}, out).left_out, 1);
}

// Ground shadows only, read off the picture: white ground, shadow colour 0.2 at
// full intensity (ground = 1 - 0.8 × amount), no fog, no edge lines.
nlohmann::json ground_shadow_style(const glm::dvec3& sun, int mode) {
  nlohmann::json style = test::style();
  style["light"]["direction"] = {sun.x, sun.y, sun.z};
  style["shadows"] = {{"volumes", 0}, {"ground", mode}, {"intensity", 1}, {"color", {0.2, 0.2, 0.2}}};
  style["background"]["ground"] = {1, 1, 1};
  style["fog"] = {{"color", {1, 1, 1}}, {"start", 1e5}, {"end", 2e5}};
  style["edges"]["strength"] = 0;
  return style;
}

// Soft ground shadows against a disc light: the visible fraction of a sun disc of
// angular radius softness × sin(elevation) (what ground.frag's ellipse average
// models), ray-cast for 64 directions over the disc, on the ground pixels. The
// soft mode must come much closer to it than the hard one in the penumbra band.
// Measured (256², 30°, softness 0.05): over the 1,558 band pixels MAE soft 0.048
// (0.073 with the earlier screen-space disc of the same radius), hard 0.239; over
// all ground pixels 0.002 vs 0.006.
// The scene as a tile holds it: glTF y-up coordinates under the y-up → z-up model
// matrix, since ground shadows fall on the plane z = 0 of the drawable's own frame
// (ground_shadow.vert; docs/tile-format.md "Frames").
MeshData as_tile_mesh(MeshData m) {
  auto to_y_up = [](std::vector<float>& v) {
    for (size_t i = 0; i + 2 < v.size(); i += 3) {
      const float y = v[i + 1], z = v[i + 2];
      v[i + 1] = z, v[i + 2] = -y;  // the inverse of (x, y, z) -> (x, -z, y)
    }
  };
  to_y_up(m.positions);
  to_y_up(m.normals);
  return m;
}

TEST_F(ShadowScene, SoftPenumbraMatchesADiscLight) {
  const MeshData scene = city();
  const MeshData tile_mesh = as_tile_mesh(scene);
  const FrameCamera cam = oblique();
  const double el = 30, softness = 0.05;
  const glm::dvec3 sun = sun_dir(60, el);
  auto amounts = [&](int mode, std::vector<uint8_t>* ground) {
    nlohmann::json style = ground_shadow_style(sun, mode);
    style["shadows"]["softness"] = softness;
    EXPECT_TRUE(gl_->bind(cam.width, cam.height).ok());
    auto mesh = gl_->mesh("soft/mesh", [&] { return Result<MeshData>::success(tile_mesh); });
    auto img = gl_->render({{*mesh.value, y_up_to_z_up(), nullptr}}, cam, style);
    EXPECT_TRUE(img.ok());
    const auto col = gl_->runner().read_float("gb_color", 4);
    std::vector<double> a(col.size() / 4, 0.0);
    if (ground) ground->assign(a.size(), 0);
    for (size_t i = 0; i < a.size(); ++i) {
      // ground colour 1 - 0.8 × amount (intensity 1, colour 0.2)
      a[i] = std::clamp((1.0 - (*img.value)[4 * i] / 255.0) / 0.8, 0.0, 1.0);
      if (ground) (*ground)[i] = col[4 * i + 3] < 0.5f;
    }
    return a;
  };
  std::vector<uint8_t> ground;
  const auto soft = amounts(2, &ground), hard = amounts(1, nullptr);
  // the disc light: 64 directions, golden-angle spiral over the disc
  const double alpha = softness * std::sin(glm::radians(el));
  const glm::dvec3 u = glm::normalize(glm::cross(sun, glm::dvec3(0, 0, 1))), v = glm::cross(u, sun);
  test::ShadowTruth truth(triangles(scene));
  std::vector<double> visible(soft.size(), 0.0);
  const int n = 64;
  for (int k = 0; k < n; ++k) {
    const double rho = alpha * std::sqrt((k + 0.5) / n), th = 2.3999632 * k;
    const glm::dvec3 d = glm::normalize(sun + rho * (std::cos(th) * u + std::sin(th) * v));
    const auto m = truth.mask(cam.view, cam.projection, cam.width, cam.height, d);
    for (size_t i = 0; i < m.size(); ++i) visible[i] += m[i] ? 1.0 / n : 0.0;
  }
  double band_soft = 0, band_hard = 0, all_soft = 0, all_hard = 0;
  size_t band = 0, all = 0;
  for (size_t i = 0; i < soft.size(); ++i) {
    if (!ground[i]) continue;
    ++all;
    all_soft += std::abs(soft[i] - visible[i]), all_hard += std::abs(hard[i] - visible[i]);
    if (visible[i] > 0.02 && visible[i] < 0.98) {
      ++band;
      band_soft += std::abs(soft[i] - visible[i]), band_hard += std::abs(hard[i] - visible[i]);
    }
  }
  ASSERT_GT(band, 500u) << "the disc light gives a penumbra band";
  band_soft /= double(band), band_hard /= double(band), all_soft /= double(all), all_hard /= double(all);
  std::printf("penumbra band %zu px: MAE soft %.3f hard %.3f; all ground %zu px: soft %.3f hard %.3f\n", band,
              band_soft, band_hard, all, all_soft, all_hard);
  EXPECT_LT(band_soft, 0.5 * band_hard);
  EXPECT_LT(band_soft, 0.065);
  EXPECT_LT(all_soft, all_hard);
}

// Hatched ground shadows in motion: a camera sliding by a third of a pixel must
// not make the hatching shimmer. Far away the lines would be closer than a pixel;
// ground.frag fades every other line out level by level instead, so the lines
// stay ≥ 4 pixels apart. Flip rate = hatched shadow pixels changing line/gap
// state between the two frames. Measured (256², shift 0.37 px): near 0.042, far
// (lines would be 0.5 px apart) 0.002 — 0.060 without the fading levels.
TEST_F(ShadowScene, HatchingIsStableInMotionFarAway) {
  const MeshData scene = test::box({-150, -150, 0}, {150, 150, 120}, 0);
  const glm::dvec3 sun = sun_dir(30, 35), target(-60, -250, 0);  // the shadow falls towards the camera
  auto frame = [&](const glm::dvec3& eye) {
    const glm::dvec3 d = target - eye;
    const FrameCamera cam = camera_at(eye, glm::degrees(std::atan2(d.x, d.y)),
                                      glm::degrees(std::atan2(d.z, std::hypot(d.x, d.y))), 45, 256, 256);
    nlohmann::json style = ground_shadow_style(sun, 3);
    style["shadows"]["hatch_spacing"] = 3;
    style["shadows"]["hatch_angle"] = 45;
    EXPECT_TRUE(gl_->bind(cam.width, cam.height).ok());
    auto mesh = gl_->mesh("hatch/mesh", [&] { return Result<MeshData>::success(as_tile_mesh(scene)); });
    auto img = gl_->render({{*mesh.value, y_up_to_z_up(), nullptr}}, cam, style);
    EXPECT_TRUE(img.ok());
    const auto cov = gl_->runner().read_float("ground_shadow", 4);
    const auto col = gl_->runner().read_float("gb_color", 4);
    std::vector<int> state(cov.size() / 4, -1);  // -1: not hatched ground, 1 line, 0 gap
    for (size_t i = 0; i < state.size(); ++i)
      if (cov[4 * i] > 0.5f && col[4 * i + 3] < 0.5f) state[i] = (*img.value)[4 * i] < 128 ? 1 : 0;
    return state;
  };
  auto flips = [&](const glm::dvec3& eye, double shift) {
    const auto a = frame(eye), b = frame(eye + glm::dvec3(shift, 0, 0));
    size_t n = 0, f = 0, line = 0;
    for (size_t i = 0; i < a.size(); ++i)
      if (a[i] >= 0 && b[i] >= 0) ++n, f += a[i] != b[i], line += a[i];
    return std::tuple{n ? double(f) / double(n) : 0.0, n ? double(line) / double(n) : 0.0, n};
  };
  // near: 3 m lines are ~6 px apart; 12× farther they would be ~0.5 px apart
  const glm::dvec3 near_eye = target + glm::dvec3(-40, -170, 120), far_eye = target + 12.0 * (near_eye - target);
  const double near_px = 2 * glm::length(near_eye - target) * std::tan(glm::radians(22.5)) / 256;  // m per pixel, roughly
  const auto [near_flip, near_line, near_n] = flips(near_eye, 0.37 * near_px);
  const auto [far_flip, far_line, far_n] = flips(far_eye, 0.37 * 12 * near_px);
  std::printf("hatching flip rate near %.3f (%zu px, lines %.2f), far %.3f (%zu px, lines %.2f)\n", near_flip, near_n,
              near_line, far_flip, far_n, far_line);
  ASSERT_GT(near_n, 2000u);
  ASSERT_GT(far_n, 100u);
  EXPECT_LT(near_flip, 0.1);
  EXPECT_LT(far_flip, 0.02);
  EXPECT_GT(far_line, 0.15);  // still lines, not one grey
  EXPECT_LT(far_line, 0.75);
}

// scripts/bench/shadows.sh: ms per frame and IoU per method (none, ground only,
// volumes, both) at the four elevations, as JSON to $MERIAN_SHADOW_BENCH.
TEST_F(ShadowScene, Benchmark) {
  const char* out = std::getenv("MERIAN_SHADOW_BENCH");
  if (!out) GTEST_SKIP() << "set MERIAN_SHADOW_BENCH=<file.json> to run";
  const MeshData scene = city();
  const MeshData volume = shadow_of(scene);
  const FrameCamera cam = oblique(512, 512);
  nlohmann::json rows = nlohmann::json::array();
  for (double el : {60.0, 30.0, 10.0, 3.0}) {
    const glm::dvec3 sun = sun_dir(60, el);  // as IoUForSunElevations
    test::ShadowTruth truth(triangles(scene));
    const auto gt = truth.mask(cam.view, cam.projection, cam.width, cam.height, sun);
    nlohmann::json style = test::style();
    style["light"]["direction"] = {sun.x, sun.y, sun.z};
    ASSERT_TRUE(gl_->bind(cam.width, cam.height).ok());
    auto mesh = gl_->mesh("bench/mesh", [&] { return Result<MeshData>::success(as_tile_mesh(scene)); });
    auto sv = gl_->mesh("bench/shadow", [&] { return Result<MeshData>::success(as_tile_mesh(volume)); });
    const nlohmann::json r = test::shadow_method_rows(*gl_, {{*mesh.value, y_up_to_z_up(), *sv.value}}, cam, style, gt, el, 5);
    ASSERT_FALSE(r.is_null());
    rows.insert(rows.end(), r.begin(), r.end());
  }
  nlohmann::json doc = {{"scene", "3 boxes, oblique camera, 512x512, OSMesa llvmpipe"}, {"rows", rows}};
  std::ofstream(out) << doc.dump(2) << "\n";
}

}  // namespace
}  // namespace merian::render
