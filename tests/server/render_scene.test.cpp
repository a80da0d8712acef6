// OSMesa draws a known scene (a box, a known camera) through the real pass graph.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <cstdlib>
#include <fstream>

#include "offscreen.h"
#include "png.h"
#include "feature_attributes.h"
#include "render_test_util.h"
#include "tile_mesh.h"

namespace merian::render {
namespace {

using test::box;
using test::project;

struct Scene {
  std::unique_ptr<Offscreen> gl;
  FrameCamera cam;
  nlohmann::json style = test::style();
  std::vector<uint8_t> rgba;
  MeshData mesh_data = box({-10, -10, 0}, {10, 10, 20}, 0);
  double scene_radius = 0;  // FrameCamera::scene_radius

  void render(int w = 256, int h = 256) {
    auto graph = load_pass_graph(test::source_dir() + "/shaders");
    ASSERT_TRUE(graph.ok()) << graph.errors[0];
    auto made = Offscreen::create(*graph.value);
    ASSERT_TRUE(made.ok()) << made.errors[0];
    gl = std::move(*made.value);
    // Light chosen so the three visible faces fall in three different bands:
    // top N·L ≈ 0.91 (light), west ≈ 0.40 (mid), south ≈ -0.10 (dark).
    style["light"]["direction"] = {-0.4, 0.1, 0.9};
    // Eye south-south-west of a 20 m box, looking at its centre.
    const glm::dvec3 target(0, 0, 10), eye(-40, -70, 55);
    const glm::dvec3 d = target - eye;
    const double heading = glm::degrees(std::atan2(d.x, d.y));
    const double pitch = glm::degrees(std::atan2(d.z, std::hypot(d.x, d.y)));
    cam = camera_at(eye, heading, pitch, 45, w, h);
    cam.scene_radius = scene_radius;
    ASSERT_TRUE(gl->bind(w, h).ok());
    auto mesh = gl->mesh("box", [&] { return Result<MeshData>::success(mesh_data); });
    ASSERT_TRUE(mesh.ok());
    auto img = gl->render({{*mesh.value, glm::dmat4(1.0)}}, cam, style);
    ASSERT_TRUE(img.ok()) << img.errors[0];
    rgba = *img.value;
    if (const char* dump = std::getenv("MERIAN_RENDER_DUMP")) {  // look at the picture
      auto png = encode_png(rgba, w, h);
      std::ofstream(std::string(dump) + "/box.png", std::ios::binary).write(reinterpret_cast<const char*>(png.data()), long(png.size()));
    }
  }
  glm::ivec2 px(glm::dvec3 p) const { return glm::ivec2(glm::floor(project(cam, p))); }
  glm::dvec3 color(glm::ivec2 p) const {
    const size_t i = (size_t(p.y) * size_t(cam.width) + size_t(p.x)) * 4;
    return glm::dvec3(rgba[i], rgba[i + 1], rgba[i + 2]) / 255.0;
  }
  glm::dvec3 expected(int band) const {
    auto base = style["base_colors"][0], tone = style["tones"]["colors"][size_t(band)];
    return {base[0].get<double>() * tone[0].get<double>(), base[1].get<double>() * tone[1].get<double>(),
            base[2].get<double>() * tone[2].get<double>()};
  }
};

TEST(RenderScene, BoxCoversItsProjectionAndNothingElse) {
  Scene s;
  s.render();
  if (HasFatalFailure()) return;
  auto alpha = s.gl->runner().read_float("gb_color", 4);
  const int w = s.cam.width, h = s.cam.height;
  // Screen-space bounding rectangle of the 8 projected corners.
  glm::dvec2 lo(1e9), hi(-1e9);
  for (int i = 0; i < 8; ++i) {
    glm::dvec2 p = project(s.cam, {i & 1 ? 10 : -10, i & 2 ? 10 : -10, i & 4 ? 20 : 0});
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  ASSERT_GT(lo.x, 0);
  ASSERT_LT(hi.x, w);
  size_t inside = 0, outside_rect = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool covered = alpha[(size_t(y) * size_t(w) + size_t(x)) * 4 + 3] > 0.5f;
      const bool in_rect = x + 1 >= lo.x && x <= hi.x && y + 1 >= lo.y && y <= hi.y;
      if (covered && !in_rect) ++outside_rect;
      if (covered) ++inside;
    }
  EXPECT_EQ(outside_rect, 0u) << "geometry drawn outside the box's projection";
  // The box fills a good part of its bounding rectangle (a cube seen obliquely: > 60 %).
  EXPECT_GT(double(inside), 0.6 * (hi.x - lo.x) * (hi.y - lo.y));
  // Face centres are covered, the top-left corner is not.
  EXPECT_GT(alpha[(size_t(s.px({0, 0, 20}).y) * size_t(w) + size_t(s.px({0, 0, 20}).x)) * 4 + 3], 0.5f);
  EXPECT_LT(alpha[3], 0.5f);
}

// Thematic roof colour by a feature style (docs/styling.md "In the passes"): the box's
// top, tagged roof, of a feature whose roof_colour is #ff0000 takes it by the rule's
// alpha; walls keep the palette. With show false the box is not drawn at all.
struct StyledBox {
  Scene s;
  explicit StyledBox(const nlohmann::json& features) {
    std::vector<uint8_t> surfaces;
    std::vector<uint32_t> fids;
    for (size_t v = 0; v < s.mesh_data.feature_ids.size(); ++v) {
      surfaces.push_back(s.mesh_data.normals[3 * v + 2] > 0.5f ? 2 : s.mesh_data.normals[3 * v + 2] < -0.5f ? 0 : 1);
      fids.push_back(0);
    }
    auto compiled = style::compile_feature_style(features, "test");
    EXPECT_TRUE(compiled.errors.empty());
    const nlohmann::json properties = {{"roof_colour", {"#ff0000"}}, {"height", {20.0}}};
    auto a = feature_attributes(fids.size(), surfaces, fids, properties, compiled.style);
    EXPECT_TRUE(a.errors.empty());
    s.mesh_data.style_colours = a.colours;
    s.mesh_data.style_flags = a.flags;
    s.style["features"] = features;
  }
};

// docs/rendering.md "Scene scale": fog tuned for a 1 km scene fogs the box
// (about 90 m away) in full; for a scene a hundred times larger it starts a
// hundred times farther and leaves the box as it is without fog.
TEST(RenderScene, FogScalesWithTheScene) {
  auto top = [](double radius, double start, double end) {
    Scene s;
    s.style["fog"] = {{"color", {1, 0, 1}}, {"start", start}, {"end", end}};
    s.scene_radius = radius;
    s.render();
    return s.color(s.px({0, 0, 20}));
  };
  const glm::dvec3 fog(1, 0, 1), clear = top(0, 1e5, 2e5);
  EXPECT_GT(glm::length(clear - fog), 0.3);
  EXPECT_LT(glm::length(top(0, 10, 20) - fog), 0.02);
  EXPECT_LT(glm::length(top(900, 10, 20) - fog), 0.02);   // below the reference radius: unscaled
  EXPECT_LT(glm::length(top(1e5, 10, 20) - clear), 0.02);  // 1,000 to 2,000 m
}

TEST(RenderScene, RoofColourRuleWeightedIntoTheBaseColour) {
  for (double weight : {1.0, 0.0}) {
    const std::string rule = "color(${roof_colour}, " + std::to_string(weight) + ")";
    StyledBox box(nlohmann::json::parse(R"({"roofColor": {"conditions": [["${roof_colour} !== ''", ")" + rule + R"("]]}})"));
    Scene& s = box.s;
    s.render();
    if (HasFatalFailure()) return;
    const auto col = s.gl->runner().read_float("gb_color", 4);
    auto at = [&](glm::dvec3 p) {
      const glm::ivec2 q = s.px(p);
      const size_t i = (size_t(q.y) * size_t(s.cam.width) + size_t(q.x)) * 4;
      return glm::dvec3(col[i], col[i + 1], col[i + 2]);
    };
    const auto base = s.style["base_colors"][0];
    const glm::dvec3 palette(base[0].get<double>(), base[1].get<double>(), base[2].get<double>());
    const glm::dvec3 top = at({0, 0, 20}), west = at({-10, 0, 10});
    const glm::dvec3 want = weight > 0 ? glm::dvec3(1, 0, 0) : palette;
    EXPECT_LT(glm::length(top - want), 0.02) << "weight " << weight;
    EXPECT_LT(glm::length(west - palette), 0.02) << "weight " << weight << ": walls keep the palette";
  }
}

TEST(RenderScene, ShowFalseHidesTheFeature) {
  for (bool shown : {true, false}) {
    nlohmann::json features;
    features["show"] = shown ? "${height} > 10" : "${height} > 30";
    StyledBox box(features);
    Scene& s = box.s;
    s.render();
    if (HasFatalFailure()) return;
    const auto ids = s.gl->runner().read_uint("gb_feature", 2);
    size_t covered = 0;
    for (size_t i = 1; i < ids.size(); i += 2) covered += ids[i] != 0;
    if (shown) EXPECT_GT(covered, 1000u);
    else EXPECT_EQ(covered, 0u) << "a hidden feature leaves no G-buffer pixel";
  }
}

TEST(RenderScene, ThreeToneBandsByNdotL) {
  Scene s;
  s.render();
  if (HasFatalFailure()) return;
  struct Face { glm::dvec3 centre; int band; const char* name; };
  const Face faces[3] = {{{0, 0, 20}, 2, "top"}, {{-10, 0, 10}, 1, "west"}, {{0, -10, 10}, 0, "south"}};
  for (const auto& f : faces) {
    const glm::dvec3 got = s.color(s.px(f.centre)), want = s.expected(f.band);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(got[c], want[c], 2.5 / 255) << f.name << " face, channel " << c;
  }
  // The background (top-left corner) is none of the box's tones.
  const glm::dvec3 corner = s.color({0, 0});
  for (int band = 0; band < 3; ++band) EXPECT_GT(glm::length(corner - s.expected(band)), 0.02);
}

TEST(RenderScene, TwoToneStyleHasTwoBands) {
  Scene s;
  s.style = test::style("two-tone");
  s.render();
  if (HasFatalFailure()) return;
  std::set<std::tuple<int, int, int>> colours;
  for (glm::dvec3 c : {glm::dvec3(0, 0, 20), glm::dvec3(-10, 0, 10), glm::dvec3(0, -10, 10)}) {
    glm::dvec3 v = s.color(s.px(c)) * 255.0;
    colours.insert({int(std::lround(v.x)), int(std::lround(v.y)), int(std::lround(v.z))});
  }
  EXPECT_EQ(colours.size(), 2u) << "three faces with N·L 0.91, 0.40, -0.10 around threshold 0.35";
}

TEST(RenderScene, EdgeMapMarksSilhouettesAndCreasesOnly) {
  Scene s;
  s.render();
  if (HasFatalFailure()) return;
  const int w = s.cam.width, h = s.cam.height;
  auto edges = s.gl->runner().read_float("edges", 4);
  auto color = s.gl->runner().read_float("gb_color", 4);
  auto at = [&](const std::vector<float>& v, int x, int y, int c) { return v[(size_t(y) * size_t(w) + size_t(x)) * 4 + size_t(c)]; };
  // Every row that crosses the box: the first covered pixel (silhouette) carries an edge.
  int rows = 0, marked = 0;
  for (int y = 1; y < h - 1; ++y) {
    for (int x = 1; x < w - 1; ++x) {
      if (at(color, x, y, 3) > 0.5f) {
        ++rows;
        if (at(edges, x, y, 0) > 0.5f) ++marked;
        break;
      }
    }
  }
  ASSERT_GT(rows, 20);
  EXPECT_EQ(marked, rows);
  // Face interiors carry none.
  for (glm::dvec3 c : {glm::dvec3(0, 0, 20), glm::dvec3(-10, 0, 10), glm::dvec3(0, -10, 10)}) {
    glm::ivec2 p = s.px(c);
    EXPECT_LT(at(edges, p.x, p.y, 0), 0.5f);
  }
  // The crease between top and west face: midpoint of the shared edge.
  glm::ivec2 crease = s.px({-10, 0, 20});
  float best = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) best = std::max(best, at(edges, crease.x + dx, crease.y + dy, 0));
  EXPECT_GT(best, 0.5f);
  // And the composed picture is darker there than on the top face.
  glm::dvec3 top = s.color(s.px({0, 0, 20}));
  glm::dvec3 line = s.color(crease);
  EXPECT_LT(line.x + line.y + line.z, top.x + top.y + top.z);
}

TEST(RenderScene, FeatureIdsReadBack) {
  Scene s;
  s.render();
  if (HasFatalFailure()) return;
  auto ids = s.gl->runner().read_uint("gb_feature", 2);
  glm::ivec2 p = s.px({0, 0, 20});
  const size_t i = (size_t(p.y) * size_t(s.cam.width) + size_t(p.x)) * 2;
  EXPECT_EQ(ids[i], 0u);      // feature 0
  EXPECT_EQ(ids[i + 1], 1u);  // drawable 1
  EXPECT_EQ(ids[0], 0xFFFFFFFFu);
  EXPECT_EQ(ids[1], 0u);
}

}  // namespace
}  // namespace merian::render

// The strokes' vertex stage finds edge i at texels 4 (i mod 1024) .. + 3 of row
// i / 1024 (shaders/strokes.vert): (p0, info) (p1, 0) (normal A, 0) (normal B, 0).
TEST(RenderScene, EdgeRecordsAreFourTexelsPerEdgeInRowsOf1024) {
  const size_t n = merian::render::kEdgesPerRow + 2;
  std::vector<float> edges(13 * n);
  for (size_t i = 0; i < edges.size(); ++i) edges[i] = float(i);
  int w = 0, h = 0;
  const std::vector<float> t = merian::render::edge_records(edges, w, h);
  ASSERT_EQ(w, 4 * merian::render::kEdgesPerRow);
  ASSERT_EQ(h, 2);
  ASSERT_EQ(t.size(), size_t(w) * size_t(h) * 4);
  for (size_t i : {size_t(0), size_t(1023), size_t(1024), n - 1}) {
    const float* e = &edges[13 * i];
    const float* o = &t[(i / 1024) * size_t(w) * 4 + (i % 1024) * 16];
    for (int k = 0; k < 4; ++k)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(o[4 * k + c], e[3 * k + c]) << "edge " << i << " texel " << k;
    EXPECT_EQ(o[3], e[12]) << "edge " << i << " info";
    EXPECT_EQ(o[7], 0.0f);
  }
  EXPECT_EQ(t.back(), 0.0f);  // the last row's padding
  int w1 = 0, h1 = 0;
  EXPECT_EQ(merian::render::edge_records(std::vector<float>(13 * 3), w1, h1).size(), size_t(12 * 4));
  EXPECT_EQ(w1, 12);
  EXPECT_EQ(h1, 1);
}
