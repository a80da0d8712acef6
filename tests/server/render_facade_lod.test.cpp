// The façade level of detail (server/src/render/facade_lod.h) on the cases both runners
// run (tests/data/facades/lod_cases.json; tests/client/facade_lod.test.mjs is the JS side).
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "facade_lod.h"

namespace {

nlohmann::json cases() {
  std::ifstream in(MERIAN_SOURCE_DIR "/tests/data/facades/lod_cases.json");
  return nlohmann::json::parse(in);
}

TEST(FacadeLod, LevelCases) {
  const auto c = cases();
  const merian::render::FacadeLodSettings s{c["settings"]["window_px"], c["settings"]["band_px"], c["settings"]["hysteresis"]};
  for (const auto& k : c["levels"])
    EXPECT_EQ(merian::render::facade_level(k["px"], s, k["previous"]), k["level"].get<int>()) << k.dump();
}

TEST(FacadeLod, BuildingsPackedAsTheUniform) {
  const auto c = cases();
  const merian::render::FacadeLodSettings s{c["settings"]["window_px"], c["settings"]["band_px"], c["settings"]["hysteresis"]};
  const auto& b = c["buildings"];
  std::vector<float> features;
  for (const auto& f : b["features"])
    for (const auto& x : f) features.push_back(x.get<float>());
  const glm::dvec3 eye{b["eye"][0], b["eye"][1], b["eye"][2]};
  const auto u = merian::render::facade_lod_uniform(features, eye, b["focal_px"], s);
  ASSERT_EQ(u.size(), size_t(4 * merian::render::kFacadeLodVec4));
  EXPECT_EQ(u[0], b["packed"].get<float>());
  for (size_t i = 1; i < u.size(); ++i) EXPECT_EQ(u[i], 0.0f);
}

TEST(FacadeLod, SettingsFromTheStyleOverTheSchemaDefaults) {
  const auto d = merian::render::facade_lod_settings(nlohmann::json::object());
  EXPECT_GT(d.window_px, d.band_px);
  EXPECT_GT(d.hysteresis, 0);
  const auto s = merian::render::facade_lod_settings({{"facades", {{"window_px", 20}}}});
  EXPECT_EQ(s.window_px, 20);
  EXPECT_EQ(s.band_px, d.band_px);
}

}  // namespace
