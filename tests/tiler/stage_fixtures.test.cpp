// End to end on the broken-input fixtures (tests/data/tiler/*.geojson): every
// input feature leaves as exactly one output feature or is listed
// incomplete; meshes stay closed after Draco; outline indices are decoded
// triangle edges; each fixture's defect shows up as the named fallback.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "run_helpers.h"

using namespace merian;

namespace {

std::string fixture(const std::string& name) { return std::string(MERIAN_TEST_DATA) + "/tiler/" + name + ".geojson"; }

// Input ids counted from the GeoJSON text itself, not through GDAL.
std::set<std::string> input_ids(const std::string& path) {
  std::ifstream in(path);
  const auto j = nlohmann::json::parse(in);
  std::set<std::string> ids;
  for (const auto& f : j["features"]) ids.insert(f["id"].is_string() ? f["id"].get<std::string>() : f["id"].dump());
  return ids;
}

struct Case {
  const char* fixture;
  std::map<std::string, std::string> expect_fallback;  // source id → reason it must list
  std::set<std::string> expect_incomplete;
  std::set<std::string> expect_no_geometry;
};

const Case kCases[] = {
    {"self_intersecting", {{"bowtie", "self_intersection_convex_hull"}, {"loop", "self_intersection_convex_hull"}}, {}, {}},
    {"duplicate_points", {{"dups", "duplicate_vertices"}, {"near_dups", "duplicate_vertices"}}, {}, {}},
    {"zero_area", {{"flat_line", "zero_area_ring"}, {"one_point", "zero_area_ring"}, {"sliver", "zero_area_ring"}}, {},
     {"flat_line", "one_point", "sliver"}},
    {"unclosed_rings", {{"open", "unclosed_ring"}}, {}, {}},
    {"holes_touching_shell", {{"touching", "hole_touching_shell_dropped"}, {"hole_outside", "hole_outside_shell_dropped"}}, {}, {}},
    {"absurd_heights",
     {{"too_tall", "height_clamped"}, {"negative", "default_height"}, {"min_above_top", "min_height_dropped"},
      {"many_levels", "height_clamped"}},
     {}, {}},
    {"unparseable_tags", {{"words", "default_height"}, {"level_list", "height_from_levels"}}, {}, {}},
    {"not_polygons", {}, {"a_point", "a_line", "no_geometry"}, {}},
    {"building_parts", {{"outline", "represented_by_parts"}}, {}, {"outline"}},
};

class Fixture : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(Fixture, EveryInputLeavesOnceAndMeshesAreClosed) {
  const Case& c = GetParam();
  TilerOptions opt;
  opt.inputs = {fixture(c.fixture)};
  opt.output = test::fresh_dir(c.fixture);
  auto run = run_tiler(opt);
  ASSERT_TRUE(run.errors.empty()) << run.errors.front();
  const auto back = test::read_back(opt.output);
  ASSERT_TRUE(back.errors.empty()) << back.errors.front();
  EXPECT_EQ(back.duplicate_ids, 0u);

  const auto ids = input_ids(opt.inputs[0]);
  std::set<std::string> out;
  for (const auto& [id, f] : back.features) out.insert(id);
  std::set<std::string> incomplete;
  for (const auto& i : back.report["incomplete"]) incomplete.insert(i["id"].get<std::string>());
  std::set<std::string> all = out;
  all.insert(incomplete.begin(), incomplete.end());
  EXPECT_EQ(all, ids);
  EXPECT_EQ(out.size() + incomplete.size(), ids.size());  // no id both out and incomplete
  EXPECT_EQ(incomplete, c.expect_incomplete);
  EXPECT_EQ(back.report["counts"]["buildings_in"], ids.size());
  EXPECT_EQ(back.report["counts"]["buildings_out"], out.size());

  EXPECT_EQ(back.outline_not_triangle_edges, 0u);
  EXPECT_GT(back.outline_pairs, 0u);
  EXPECT_EQ(back.features_not_closed, 0u);
  EXPECT_EQ(back.features_negative_volume, 0u);
  EXPECT_EQ(back.report["counts"]["triangles"], back.triangles);

  for (const auto& [id, reason] : c.expect_fallback) {
    ASSERT_TRUE(back.features.count(id)) << id;
    const std::string fb = back.features.at(id).row["fallbacks"];
    EXPECT_NE(fb.find(reason), std::string::npos) << id << " has fallbacks '" << fb << "', expected " << reason;
  }
  // report.json fallback counts agree with the per-feature lists
  std::map<std::string, long> counted;
  for (const auto& [id, f] : back.features) {
    std::stringstream fb(f.row["fallbacks"].get<std::string>());
    for (std::string reason; std::getline(fb, reason, ',');) ++counted[reason];
  }
  for (const auto& [reason, n] : back.report["fallbacks"].items()) EXPECT_EQ(counted[reason], n.get<long>()) << reason;
  EXPECT_EQ(counted.size(), back.report["fallbacks"].size());
  for (const auto& [id, f] : back.features) EXPECT_EQ(f.geometry, !c.expect_no_geometry.count(id)) << id;
}

INSTANTIATE_TEST_SUITE_P(Tiler, Fixture, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.fixture); });

TEST(FixtureDetails, HeightsAndTagsFromGeoJson) {
  TilerOptions opt;
  opt.inputs = {fixture("unparseable_tags")};
  opt.output = test::fresh_dir("unparseable_tags_details");
  ASSERT_TRUE(run_tiler(opt).errors.empty());
  const auto back = test::read_back(opt.output);
  EXPECT_FLOAT_EQ(back.features.at("metres_with_unit").row["height"].get<float>(), 12.0f);
  EXPECT_EQ(back.features.at("level_list").row["levels"], 3);
  EXPECT_EQ(back.features.at("roof_number").row["roof_shape"], "9.0");
  EXPECT_NEAR(back.features.at("feet").row["height"].get<float>(), 12.192f, 1e-4);
  EXPECT_EQ(back.features.at("feet").row["name"], "Feet Hall");
  EXPECT_EQ(back.report["invalid_tags"]["roof:shape"], 1);
  EXPECT_EQ(back.report["invalid_tags"]["building:levels"], 2);
  EXPECT_EQ(back.report["invalid_tags"]["height"], 1);
}

TEST(FixtureDetails, PartsCarryTheGeometry) {
  TilerOptions opt;
  opt.inputs = {fixture("building_parts")};
  opt.output = test::fresh_dir("building_parts_details");
  ASSERT_TRUE(run_tiler(opt).errors.empty());
  const auto back = test::read_back(opt.output);
  EXPECT_EQ(back.report["counts"]["represented_by_parts"], 1);
  EXPECT_EQ(back.report["counts"]["parts"], 2);
  EXPECT_EQ(back.features.at("part_high").row["building"], "yes");
  EXPECT_FLOAT_EQ(back.features.at("part_high").row["height"].get<float>(), 30.0f);
  // outline, two parts and the lonely building: 3 closed shells
  // (the outline has a row but no triangles)
  EXPECT_EQ(back.features.size(), 4u);
}

TEST(FixtureDetails, OsmRelationsWaysAndClippedObjects) {
  TilerOptions opt;
  opt.inputs = {std::string(MERIAN_TEST_DATA) + "/tiler/osm_relations.osm"};
  opt.output = test::fresh_dir("osm_relations");
  auto run = run_tiler(opt);
  ASSERT_TRUE(run.errors.empty()) << run.errors.front();
  const auto back = test::read_back(opt.output);
  ASSERT_TRUE(back.errors.empty());
  std::map<std::string, std::string> incomplete;
  for (const auto& i : back.report["incomplete"]) incomplete[i["id"]] = i["reason"];
  // clipped: a way with a node outside the file, a relation with a missing way
  EXPECT_EQ(incomplete.size(), 2u);
  EXPECT_NE(incomplete["way/105"].find("nodes missing"), std::string::npos);
  EXPECT_NE(incomplete["relation/202"].find("member ways missing"), std::string::npos);
  // not buildings (coastline, building=no, a footway) are not objects at all
  for (const char* id : {"relation/203", "relation/204", "way/111", "way/101", "way/106"}) EXPECT_FALSE(back.features.count(id)) << id;
  EXPECT_EQ(back.report["counts"]["buildings_in"], 8);
  // courtyard assembled from a split, partly reversed outer and an inner way:
  // (30×30 − 10×10) m² × 5 levels × 3 m
  const auto& court = back.features.at("relation/201");
  EXPECT_EQ(court.row["building"], "apartments");
  EXPECT_FLOAT_EQ(court.row["height"].get<float>(), 15.0f);
  EXPECT_NEAR(court.volume, 800.0 * 15.0, 0.03 * 800 * 15);
  EXPECT_NE(back.features.at("way/107").row["fallbacks"].get<std::string>().find("unclosed_ring"), std::string::npos);
  EXPECT_FALSE(back.features.at("way/108").geometry);  // represented by its parts
  EXPECT_TRUE(back.features.at("way/109").geometry);
  EXPECT_EQ(back.features_not_closed, 0u);
  EXPECT_EQ(back.outline_not_triangle_edges, 0u);
}

TEST(FixtureDetails, EmptyInputGivesAnEmptyValidTileset) {
  TilerOptions opt;
  opt.inputs = {fixture("empty")};
  opt.output = test::fresh_dir("empty");
  auto run = run_tiler(opt);
  ASSERT_TRUE(run.errors.empty()) << run.errors.front();
  const auto back = test::read_back(opt.output);
  EXPECT_EQ(back.report["counts"]["buildings_in"], 0);
  EXPECT_EQ(back.tileset["asset"]["version"], "1.1");
  EXPECT_EQ(back.tileset["root"]["boundingVolume"]["box"].size(), 12u);
  EXPECT_FALSE(back.tileset["root"].contains("content"));
  EXPECT_TRUE(back.tiles.empty());
}
