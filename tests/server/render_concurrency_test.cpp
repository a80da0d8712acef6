// Several threads rendering at once get the same pictures as one thread alone.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "offscreen.h"
#include "render_test_util.h"
#include "thumbnail.h"

namespace merian::render {
namespace {

std::vector<uint8_t> draw_boxes(Offscreen& gl, int w, int h, double heading) {
  const auto style = test::style();
  if (!gl.bind(w, h).ok()) return {};
  std::vector<Drawable> drawables;
  for (int i = 0; i < 4; ++i) {
    auto mesh = gl.mesh("box" + std::to_string(i), [i] {
      const float x = float(i) * 30.0f - 45.0f;
      return Result<MeshData>::success(test::box({x, -10, 0}, {x + 20, 10, 10.0f + 10.0f * float(i)}, float(i)));
    });
    if (!mesh.ok()) return {};
    drawables.push_back({*mesh.value, glm::dmat4(1.0)});
  }
  auto img = gl.render(drawables, camera_at({0, -150, 90}, heading, -30, 45, w, h), style);
  gl.unbind();
  return img.ok() ? *img.value : std::vector<uint8_t>{};
}

TEST(RenderConcurrency, ThreadsWithTheirOwnContextsAgree) {
  auto graph = load_pass_graph(test::source_dir() + "/shaders");
  ASSERT_TRUE(graph.ok());
  auto ref_gl = Offscreen::create(*graph.value);
  ASSERT_TRUE(ref_gl.ok());
  const std::vector<uint8_t> ref = draw_boxes(**ref_gl.value, 200, 150, 10);
  ASSERT_EQ(ref.size(), 200u * 150u * 4u);
  const std::vector<uint8_t> other = draw_boxes(**ref_gl.value, 200, 150, 25);
  ASSERT_NE(ref, other) << "the picture must depend on the camera";

  constexpr int kThreads = 3;
  std::vector<std::vector<uint8_t>> got(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      auto gl = Offscreen::create(*graph.value);
      if (!gl.ok()) return;
      for (int k = 0; k < 3; ++k) got[size_t(t)] = draw_boxes(**gl.value, 200, 150, 10);
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_TRUE(got[size_t(t)] == ref) << "thread " << t;
}

// Through the public API: requests from several threads share the context pool.
// Needs a real tileset (MERIAN_HELSINKI_TILESET), as tiles are Draco glbs.
TEST(RenderConcurrency, RendererRequestsFromThreadsAgree) {
  const char* dir = std::getenv("MERIAN_HELSINKI_TILESET");
  if (!dir || !std::filesystem::exists(std::filesystem::path(dir) / "tileset.json"))
    GTEST_SKIP() << "MERIAN_HELSINKI_TILESET not set";
  auto renderer = create_renderer(test::source_dir() + "/shaders");
  ASSERT_TRUE(renderer.ok()) << renderer.errors[0];
  ThumbnailRequest req;
  req.tileset_dir = dir;
  req.camera = {24.9384, 60.1699, 600, 20, -35, 45};
  req.width = req.height = 256;
  req.style = test::style();
  auto ref = (*renderer.value)->render_rgba(req);
  ASSERT_TRUE(ref.ok()) << ref.errors[0];
  constexpr int kThreads = 4;
  std::vector<Result<std::vector<uint8_t>>> got(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) threads.emplace_back([&, t] { got[size_t(t)] = (*renderer.value)->render_rgba(req); });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_TRUE(got[size_t(t)].ok()) << got[size_t(t)].errors[0];
    EXPECT_TRUE(*got[size_t(t)].value == *ref.value) << "thread " << t;
  }
  auto png = (*renderer.value)->render_png(req);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(std::vector<uint8_t>(png.value->begin(), png.value->begin() + 4), (std::vector<uint8_t>{0x89, 'P', 'N', 'G'}));
}

TEST(RenderConcurrency, BadRequestsAreErrorsNotCrashes) {
  auto renderer = create_renderer(test::source_dir() + "/shaders");
  ASSERT_TRUE(renderer.ok()) << renderer.errors[0];
  ThumbnailRequest req;
  req.tileset_dir = "/nonexistent";
  req.style = test::style();
  auto r = (*renderer.value)->render_png(req);
  EXPECT_FALSE(r.ok());
  req.style["tones"]["thresholds"] = {0.5};
  r = (*renderer.value)->render_png(req);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].find("style.tones.thresholds"), std::string::npos);
  EXPECT_FALSE(create_renderer("/nonexistent").ok());
}

}  // namespace
}  // namespace merian::render
