// Tile selection against the case file both runners run (tests/data/selection/cases.json,
// docs/rendering.md "Tile selection"); tests/client/selection_cases.test.mjs runs the
// same cases through client/src/core/traversal.js.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <nlohmann/json.hpp>

#include "camera.h"
#include "tileset.h"

namespace merian::render {
namespace {

using nlohmann::json;

const std::string kDir = std::string(MERIAN_SOURCE_DIR) + "/tests/data/selection";

json load_cases() {
  std::ifstream in(kDir + "/cases.json");
  return json::parse(in);
}

// Content URIs of node indices, as the case file names them.
json uris(const Tileset& ts, const std::string& dir, const std::vector<int>& nodes) {
  json out = json::array();
  for (int i : nodes) out.push_back(ts.nodes[size_t(i)].content.substr(dir.size() + 1));
  return out;
}

TEST(RenderSelectionCases, SameSelectionAsTheViewer) {
  const json cases = load_cases().at("cases");
  ASSERT_GE(cases.size(), 10u);
  for (const json& c : cases) {
    SCOPED_TRACE(c.at("name").get<std::string>());
    const std::string dir = kDir + "/" + c.at("fixture").get<std::string>();
    auto ts = load_tileset(dir);
    ASSERT_TRUE(ts.ok()) << ts.errors.at(0);
    const json& cam = c.at("camera");
    const json& eye = cam.at("eye");
    const FrameCamera fc = camera_at({eye[0].get<double>(), eye[1].get<double>(), eye[2].get<double>()},
                                     cam.at("heading").get<double>(), cam.at("pitch").get<double>(),
                                     cam.at("fov").get<double>(), cam.at("width").get<int>(), cam.at("height").get<int>());
    std::set<std::string> ready;
    const bool all = !c.contains("loaded");
    if (!all)
      for (const auto& u : c["loaded"]) ready.insert(u.get<std::string>());
    for (const auto& u : c.value("failed", json::array())) ready.insert(u.get<std::string>());
    const Tileset& t = *ts.value;
    auto is_ready = [&](int i) { return all || ready.count(t.nodes[size_t(i)].content.substr(dir.size() + 1)) > 0; };
    const Selection s = select_tiles(t, fc, c.at("max_sse").get<double>(), is_ready);
    EXPECT_EQ(uris(t, dir, s.selected), c.at("selected"));
    EXPECT_EQ(uris(t, dir, s.requested), c.at("requested"));
  }
}

TEST(RenderSelectionCases, BrokenTilesetsAreRefusedWithTheirReason) {
  const json broken = load_cases().at("broken");
  ASSERT_FALSE(broken.empty());
  for (const json& b : broken) {
    SCOPED_TRACE(b.at("name").get<std::string>());
    auto ts = load_tileset(kDir + "/" + b.at("fixture").get<std::string>());
    ASSERT_FALSE(ts.ok());
    EXPECT_NE(ts.errors.at(0).find(b.at("error").get<std::string>()), std::string::npos) << ts.errors[0];
  }
}

}  // namespace
}  // namespace merian::render
