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

// Mixed sizes, styles and cameras at once: each equals its own single-thread picture
// (contexts change size between requests; styles are per request).
TEST(RenderConcurrency, MixedRequestsFromThreadsMatchTheirReferences) {
  const char* dir = std::getenv("MERIAN_HELSINKI_TILESET");
  if (!dir || !std::filesystem::exists(std::filesystem::path(dir) / "tileset.json"))
    GTEST_SKIP() << "MERIAN_HELSINKI_TILESET not set";
  auto renderer = create_renderer(test::source_dir() + "/shaders");
  ASSERT_TRUE(renderer.ok()) << renderer.errors[0];
  std::vector<ThumbnailRequest> reqs(4);
  for (size_t i = 0; i < reqs.size(); ++i) {
    reqs[i].tileset_dir = dir;
    reqs[i].camera = {24.9443, 60.1626, 500.0 + 100.0 * double(i), 30.0 * double(i), -40, 45};
    reqs[i].width = 128 + 64 * int(i);
    reqs[i].height = 96 + 32 * int(i);
    reqs[i].style = test::style(i % 2 ? "two-tone" : "default");
  }
  reqs[3].use_bbox = true;  // the server-only bbox camera over the extract's middle
  const double bbox[4] = {24.940, 60.168, 24.949, 60.175};
  std::copy(bbox, bbox + 4, reqs[3].bbox);
  std::vector<std::vector<uint8_t>> refs;
  for (const auto& r : reqs) {
    auto img = (*renderer.value)->render_rgba(r);
    ASSERT_TRUE(img.ok()) << img.errors[0];
    ASSERT_EQ(img.value->size(), size_t(r.width) * size_t(r.height) * 4);
    refs.push_back(*img.value);
  }
  // The pictures differ from each other (sizes aside): two of the same size would be equal only by a bug.
  EXPECT_NE(refs[0], refs[1]);
  std::vector<std::vector<uint8_t>> got(reqs.size() * 2);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < got.size(); ++t)
    threads.emplace_back([&, t] {
      auto img = (*renderer.value)->render_rgba(reqs[t % reqs.size()]);
      if (img.ok()) got[t] = *img.value;
    });
  for (auto& th : threads) th.join();
  for (size_t t = 0; t < got.size(); ++t) EXPECT_TRUE(got[t] == refs[t % reqs.size()]) << "request " << t % reqs.size();
  // The bbox view shows buildings: dark edge pixels in it.
  size_t dark = 0;
  for (size_t i = 0; i < refs[3].size(); i += 4) dark += refs[3][i] + refs[3][i + 1] + refs[3][i + 2] < 3 * 90;
  EXPECT_GT(double(dark) / double(refs[3].size() / 4), 0.01);
}

TEST(RenderConcurrency, TileCacheEvictsLeastRecentlyUsed) {
  auto graph = load_pass_graph(test::source_dir() + "/shaders");
  ASSERT_TRUE(graph.ok());
  auto made = Offscreen::create(*graph.value);
  ASSERT_TRUE(made.ok());
  Offscreen& gl = **made.value;
  ASSERT_TRUE(gl.bind(32, 32).ok());
  int loads = 0;
  auto load = [&] { ++loads; return Result<MeshData>::success(test::box({0, 0, 0}, {1, 1, 1}, 0)); };
  for (const char* k : {"a", "b", "c"}) ASSERT_TRUE(gl.mesh(k, load).ok());
  const size_t one = gl.cached_bytes() / 3;
  gl.cache_capacity = 2 * one;
  ASSERT_TRUE(gl.mesh("a", load).ok());  // a is now the most recent: b is the oldest
  gl.trim(1);
  EXPECT_EQ(gl.cached_bytes(), 2 * one);
  EXPECT_EQ(loads, 3);
  ASSERT_TRUE(gl.mesh("a", load).ok());
  ASSERT_TRUE(gl.mesh("c", load).ok());
  EXPECT_EQ(loads, 3) << "a and c stayed cached";
  ASSERT_TRUE(gl.mesh("b", load).ok());
  EXPECT_EQ(loads, 4) << "b was evicted and loaded again";
  gl.unbind();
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

// A broken pass graph or shader fails at start-up, naming what is broken.
TEST(RenderConcurrency, BrokenShadersAndGraphsFailAtStartup) {
  namespace fs = std::filesystem;
  const fs::path src = test::source_dir() + "/shaders";
  const fs::path dir = fs::temp_directory_path() / ("merian_render_shaders_" + std::to_string(::getpid()));
  auto copy = [&] {
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy(src, dir, fs::copy_options::recursive);  // with shaders/strokes/
  };
  copy();
  {
    std::ifstream in(dir / "compose.frag");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("void main"), 9, "void broken main");
    std::ofstream(dir / "compose.frag") << text;
  }
  auto r = create_renderer(dir.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].find("compose.frag"), std::string::npos) << r.errors[0];

  copy();
  auto graph = test::read_json((dir / "passes.json").string());
  graph["passes"][1]["inputs"]["u_depth"] = "no_such_target";
  std::ofstream(dir / "passes.json") << graph.dump();
  r = create_renderer(dir.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].find("unknown target 'no_such_target'"), std::string::npos) << r.errors[0];

  copy();
  fs::remove(dir / "edge_map.frag");
  r = create_renderer(dir.string());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].find("edge_map.frag"), std::string::npos) << r.errors[0];
  fs::remove_all(dir);
}

}  // namespace
}  // namespace merian::render
