// server/src/render/pass_graph.cpp: the real passes.json parses; every broken variant
// of tests/data/passes/broken.json is refused with the reason the case names
// (tests/client/pass_graph.test.mjs runs the same cases in JS); the scene scale
// against tests/data/passes/scene_scale.json.
#include <gtest/gtest.h>

#include <algorithm>

#include "pass_graph.h"
#include "render_test_util.h"

using namespace merian::render;
using nlohmann::json;

namespace {

const std::string kShaders = test::source_dir() + "/shaders";

json edited(json doc, const json& edits) {
  for (const json& e : edits) {
    if (e.contains("set")) {
      doc[json::json_pointer(e["set"].get<std::string>())] = e["value"];
    } else {
      const json::json_pointer p(e["remove"].get<std::string>());
      json& parent = doc[p.parent_pointer()];
      if (parent.is_array()) parent.erase(std::stoul(p.back()));
      else parent.erase(p.back());
    }
  }
  return doc;
}

TEST(RenderPassGraph, TheRealGraphConforms) {
  auto g = load_pass_graph(kShaders);
  ASSERT_TRUE(g.ok()) << g.errors[0];
  EXPECT_FALSE(g.value->passes.empty());
}

TEST(RenderPassGraph, EveryBrokenVariantIsRefusedWithItsReason) {
  const json real = test::read_json(kShaders + "/passes.json");
  const json cases = test::read_json(test::source_dir() + "/tests/data/passes/broken.json")["cases"];
  ASSERT_GT(cases.size(), 20u);
  for (const json& c : cases) {
    const std::string name = c["name"];
    auto r = parse_pass_graph(edited(real, c["edits"]), kShaders);
    ASSERT_FALSE(r.ok()) << name << ": accepted";
    if (c.contains("at")) {
      // The schema failure names `at` or a place below it.
      const std::string prefix = "passes.json: " + c["at"].get<std::string>();
      const std::string& e = r.errors[0];
      EXPECT_TRUE(e.rfind(prefix, 0) == 0 && e.size() > prefix.size() &&
                  (e.compare(prefix.size(), 2, ": ") == 0 || e[prefix.size()] == '/'))
          << name << ": " << e;
    } else {
      EXPECT_EQ(r.errors[0], c["error"].get<std::string>()) << name;
    }
  }
}

TEST(RenderPassGraph, AMissingSchemaIsAnError) {
  auto r = parse_pass_graph(test::read_json(kShaders + "/passes.json"), "/nonexistent");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].find("passes.schema.json: cannot read"), std::string::npos) << r.errors[0];
}

}  // namespace

TEST(RenderPassGraph, SceneScaleCases) {
  const json doc = test::read_json(test::source_dir() + "/tests/data/passes/scene_scale.json");
  for (const json& c : doc["cases"])
    EXPECT_DOUBLE_EQ(scene_scale(c["radius"].get<double>(), c["reference"].get<double>()), c["scale"].get<double>())
        << c["name"].get<std::string>();
  auto g = load_pass_graph(kShaders);
  ASSERT_TRUE(g.ok()) << g.errors[0];
  EXPECT_EQ(g.value->reference_radius, doc["reference_radius"].get<double>());
  std::vector<std::string> scaled;
  for (const auto& p : g.value->passes)
    for (const auto& u : p.uniforms)
      if (u.scene_reference > 0) scaled.push_back(p.name + "/" + u.name);
  std::sort(scaled.begin(), scaled.end());
  EXPECT_EQ(scaled, doc["scaled"].get<std::vector<std::string>>());
}
