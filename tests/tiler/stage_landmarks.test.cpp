// Landmarks (tiler/src/model/landmarks.cpp, --landmarks): a CityJSON model
// replaces the generated building it overlaps most or that has its id; one
// overlapping nothing becomes a building of its own. Fixture:
// tests/data/tiler/cityjson_landmarks.city.json over cityjson_small.city.json
// (TOWER: 10×10×40 m LoD3 part over B2; "B3" by id, 8×6×12 m; FAR: 5×5×5 m).
// A street block whose every building is a landmark, through every level
// (tests/data/tiler/all_landmark_cell.osm).
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <set>
#include <sstream>

#include "merian/tiler.h"
#include "run_helpers.h"

using namespace merian;

namespace {

// Ground squares and tree tiles (docs/tile-format.md "Ground features", "Trees") hold no buildings.
bool not_buildings(const std::string& uri) { return uri.rfind("tiles/ground/", 0) == 0 || uri.rfind("tiles/trees/", 0) == 0; }
const std::string data = MERIAN_TEST_DATA "/tiler/";
}

TEST(Landmarks, ReplaceByOverlapAndIdAndAddTheRest) {
  TilerOptions opt;
  opt.inputs = {data + "cityjson_small.city.json"};
  opt.landmarks = {data + "cityjson_landmarks.city.json"};
  opt.output = test::fresh_dir("landmarks");
  opt.roofs.skeleton_workers = 0;
  auto r = run_tiler(opt);
  ASSERT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors.front());
  const auto back = test::read_back(opt.output);
  EXPECT_TRUE(back.errors.empty());
  const auto& c = back.report["counts"];
  EXPECT_EQ(c["landmarks"], 3);
  EXPECT_EQ(c["landmarks_by_id"], 1);
  EXPECT_EQ(c["landmarks_by_overlap"], 1);
  EXPECT_EQ(c["landmarks_added"], 1);
  EXPECT_EQ(c["buildings_out"], 6);
  EXPECT_EQ(c["buildings_in"].get<long>(), c["buildings_out"].get<long>() + c["incomplete"].get<long>());
  EXPECT_EQ(back.report["fallbacks"]["landmark"], 3);
  EXPECT_EQ(back.features_not_closed, 0u);  // the fixture's solids are closed: so are their triangles
  EXPECT_EQ(back.features_negative_volume, 0u);

  ASSERT_TRUE(back.features.count("B2"));
  const auto& tower = back.features.at("B2");
  EXPECT_NE(tower.row["fallbacks"].get<std::string>().find("landmark"), std::string::npos);
  EXPECT_NEAR(tower.row["height"].get<double>(), 40.0, 1e-3);
  EXPECT_NEAR(tower.volume, 4000.0, 4.0);  // the LoD3 part, not the Building's LoD1 block
  ASSERT_TRUE(back.features.count("B3"));
  EXPECT_NEAR(back.features.at("B3").volume, 576.0, 1.0);
  ASSERT_TRUE(back.features.count("landmark/FAR"));
  EXPECT_NEAR(back.features.at("landmark/FAR").volume, 125.0, 0.5);
  // the others are untouched
  ASSERT_TRUE(back.features.count("B1_1"));
  EXPECT_EQ(back.features.at("B1_1").row["fallbacks"].get<std::string>().find("landmark"), std::string::npos);
}

TEST(Landmarks, BrokenLandmarkFileIsAReadError) {
  TilerOptions opt;
  opt.inputs = {data + "cityjson_small.city.json"};
  opt.landmarks = {data + "cityjson_no_transform.city.json"};
  opt.output = test::fresh_dir("landmarks_broken");
  auto r = run_tiler(opt);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.value->error, RunError::read);
  EXPECT_NE(r.errors.front().find("--landmarks"), std::string::npos) << r.errors.front();
}

TEST(Landmarks, OptionIsInTheTable) {
  FILE* p = popen(MERIAN_TILER_BIN " --help", "r");
  ASSERT_NE(p, nullptr);
  std::string help;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) help.append(buf, n);
  pclose(p);
  EXPECT_NE(help.find("--landmarks FILE"), std::string::npos);
  EXPECT_NE(help.find("CityJSON"), std::string::npos);
}

// tests/data/tiler/all_landmark_cell.osm: streets every 100 m close four
// blocks; the south-west one holds a church, a chapel and a museum (all
// landmarks by config/landmarks.json), each other block four 30 m houses 15 m
// apart. With two features per tile the landmark block is an inner tile of
// landmarks alone, above three leaves.
TEST(Landmarks, CellOfLandmarksOnlyKeepsThemAtEveryLevel) {
  TilerOptions opt;
  opt.inputs = {data + "all_landmark_cell.osm"};
  opt.output = test::fresh_dir("all_landmark_cell");
  opt.roofs.skeleton_workers = 0;
  opt.partition.max_features_per_tile = 2;
  opt.generalize.enabled = true;
  auto r = run_tiler(opt);
  ASSERT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors.front());
  const auto back = test::read_back(opt.output);
  for (const auto& e : back.errors) ADD_FAILURE() << e;
  EXPECT_EQ(back.features_not_closed, 0u);
  EXPECT_EQ(back.report["generalization"]["landmark_tier"], 3);
  const std::set<std::string> landmarks = {"way/1007", "way/1008", "way/1009"};

  using json = nlohmann::json;
  auto props = [&](const json& t) {
    auto tile = read_glb_file(opt.output + "/" + t["content"]["uri"].get<std::string>());
    EXPECT_TRUE(tile.ok());
    return tile.ok() ? tile.value->properties["properties"] : json::object();
  };
  std::function<void(const json&, std::set<std::string>&)> below = [&](const json& t, std::set<std::string>& ids) {
    if (!t.contains("children")) {
      const json p = props(t);
      for (const auto& s : p["source_id"]) ids.insert(s.get<std::string>());
      return;
    }
    for (const auto& k : t["children"])
      if (k.contains("content") && !not_buildings(k["content"]["uri"].get<std::string>())) below(k, ids);
  };
  int landmark_only = 0;
  std::function<void(const json&, double)> visit = [&](const json& t, double parent_error) {
    if (!t.contains("content") || not_buildings(t["content"]["uri"].get<std::string>())) return;
    const double e = t["geometricError"].get<double>();
    EXPECT_LE(e, parent_error);
    if (!t.contains("children")) return;
    std::set<std::string> ids;
    below(t, ids);
    // each building below is a member of exactly one solid; a landmark is its own
    const json p = props(t);
    std::multiset<std::string> members;
    for (std::size_t f = 0; f < p["members"].size(); ++f) {
      std::stringstream in(p["members"][f].get<std::string>());
      std::vector<std::string> ms;
      for (std::string m; std::getline(in, m, ',');) ms.push_back(m);
      members.insert(ms.begin(), ms.end());
      if (landmarks.count(p["source_id"][f].get<std::string>())) {
        EXPECT_EQ(ms, std::vector<std::string>{p["source_id"][f].get<std::string>()});
        EXPECT_FALSE(p["landmark"][f].get<std::string>().empty());
      }
    }
    for (const auto& id : ids) EXPECT_EQ(members.count(id), 1u) << id << " in " << t["content"]["uri"];
    EXPECT_EQ(members.size(), ids.size()) << t["content"]["uri"];
    // the measured error: a 30 m house lost from its block would count its
    // half-diagonal, 21 m; here only the roofs (3 m) go (the root also takes
    // the ground subtree's error, the tallest building)
    if (&t != &back.tileset["root"]) EXPECT_LT(e, 3.0) << t["content"]["uri"];
    bool all_landmarks = true;
    for (const auto& id : ids) all_landmarks = all_landmarks && landmarks.count(id);
    if (all_landmarks) {
      ++landmark_only;
      EXPECT_EQ(p["source_id"].size(), ids.size());  // nothing merged: one solid per landmark
    }
    for (const auto& k : t["children"]) visit(k, e);
  };
  visit(back.tileset["root"], back.tileset["geometricError"].get<double>());
  EXPECT_EQ(landmark_only, 1);
}
