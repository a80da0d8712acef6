// Landmarks (tiler/src/model/landmarks.cpp, --landmarks): a CityJSON model
// replaces the generated building it overlaps most or that has its id; one
// overlapping nothing becomes a building of its own. Fixture:
// tests/data/tiler/cityjson_landmarks.city.json over cityjson_small.city.json
// (TOWER: 10×10×40 m LoD3 part over B2; "B3" by id, 8×6×12 m; FAR: 5×5×5 m).
#include <gtest/gtest.h>

#include <cstdio>

#include "merian/tiler.h"
#include "run_helpers.h"

using namespace merian;

namespace {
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
