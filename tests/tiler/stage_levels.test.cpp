// Generalized levels end to end (docs/tile-format.md "Levels") on a city
// built by `replicate` from the Helsinki extract (2 × 2, 2,500 buildings):
// every inner tile depicts each building below it exactly once, REPLACE
// refinement, measured and monotone geometric error, landmarks at every
// level, leaves byte-identical to a run without --generalize, levels byte-identical
// between runs.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "run_helpers.h"

using namespace merian;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

struct City {
  std::string pbf, dir, flat_dir, again_dir;
  json tileset;
};

// The three runs every test of this file reads: the city generalized, the same
// without --generalize, and the generalized run again (determinism). Tiling is
// the expensive part, so ctest runs it once as the fixture `levels_city`
// (`merian_levels_test --tile-city=DIR`, tests/tiler/CMakeLists.txt) and hands
// DIR to every case through MERIAN_LEVELS_CITY; run alone, the binary tiles
// into a fresh directory of its own.
City paths(const std::string& base) {
  City c;
  c.pbf = base + "/city.osm.pbf";
  c.dir = base + "/tiles";
  c.flat_dir = base + "/flat";
  c.again_dir = base + "/again";
  return c;
}

TilerOptions options(const City& c, const std::string& out, bool generalize) {
  TilerOptions opt;
  opt.inputs = {c.pbf};
  opt.output = out;
  opt.roofs.skeleton_workers = 2;
  opt.generalize.enabled = generalize;
  return opt;
}

// Tiles the city into base; the empty file `complete` says all three runs succeeded.
bool tile_city(const std::string& base) {
  fs::remove_all(base);
  fs::create_directories(base);
  const City c = paths(base);
  if (!replicate_osm(MERIAN_HELSINKI_PBF, c.pbf, ReplicateOptions{2, 0.05}).ok()) return false;
  for (const auto& [out, generalize] : {std::pair{c.dir, true}, {c.flat_dir, false}, {c.again_dir, true}}) {
    auto r = run_tiler(options(c, out, generalize));
    for (const auto& e : r.errors) std::fprintf(stderr, "%s: %s\n", out.c_str(), e.c_str());
    if (!r.errors.empty()) return false;
  }
  std::ofstream(base + "/complete");
  return true;
}

const City& city() {
  static City c = [] {
    const char* given = std::getenv("MERIAN_LEVELS_CITY");
    const std::string base = given ? given : test::fresh_dir("levels");
    if (!given) {
      EXPECT_TRUE(tile_city(base));
    }
    EXPECT_TRUE(fs::exists(base + "/complete")) << base << ": the fixture levels_city did not finish";
    City c = paths(base);
    c.tileset = test::read_back(c.dir).tileset;
    return c;
  }();
  return c;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string x; std::getline(in, x, ',');) out.push_back(x);
  return out;
}

// The ground and tree subtrees (docs/tile-format.md "Ground features", "Trees"): refine ADD over
// flat ground tiles or tree tiles, no buildings.
bool ground_subtree(const json& t) {
  if (t.contains("content") || !t.contains("children") || t["children"].empty() || !t["children"][0].contains("content")) return false;
  const std::string uri = t["children"][0]["content"]["uri"].get<std::string>();
  return uri.rfind("tiles/ground/", 0) == 0 || uri.rfind("tiles/trees/", 0) == 0;
}

// source ids with geometry below a tile (its leaves), and the tile's depicted members
void leaves_below(const json& t, const std::string& dir, std::set<std::string>& ids) {
  if (!t.contains("children")) {
    auto tile = read_glb_file(dir + "/" + t["content"]["uri"].get<std::string>());
    ASSERT_TRUE(tile.ok());
    std::set<uint32_t> drawn(tile.value->primitives[0].feature_ids.begin(), tile.value->primitives[0].feature_ids.end());
    const auto& sid = tile.value->properties["properties"]["source_id"];
    for (uint32_t f : drawn) ids.insert(sid[f].get<std::string>());
    return;
  }
  for (const auto& k : t["children"])
    if (!ground_subtree(k)) leaves_below(k, dir, ids);
}

// The building tiles of the tree, parents before children (the ground subtree left out).
void walk(const json& t, const std::function<void(const json&, const json*)>& f, const json* parent = nullptr) {
  f(t, parent);
  if (t.contains("children"))
    for (const auto& k : t["children"])
      if (!ground_subtree(k)) walk(k, f, &t);
}

}  // namespace

TEST(Levels, InnerTilesDepictEveryBuildingBelowExactlyOnce) {
  const City& c = city();
  int inner = 0;
  walk(c.tileset["root"], [&](const json& t, const json*) {
    EXPECT_EQ(t["refine"], "REPLACE");
    if (!t.contains("children")) return;
    ++inner;
    ASSERT_TRUE(t.contains("content"));
    auto tile = read_glb_file(c.dir + "/" + t["content"]["uri"].get<std::string>());
    ASSERT_TRUE(tile.ok()) << tile.errors.front();
    const auto& props = tile.value->properties["properties"];
    std::multiset<std::string> members;
    for (std::size_t f = 0; f < props["members"].size(); ++f) {
      const auto ids = split(props["members"][f].get<std::string>());
      EXPECT_EQ(ids.size(), props["member_count"][f].get<uint32_t>());
      members.insert(ids.begin(), ids.end());
    }
    std::set<std::string> below;
    leaves_below(t, c.dir, below);
    // drawn or counted below a pixel: never twice, never a building from elsewhere
    for (const auto& m : members) EXPECT_EQ(members.count(m), 1u) << m;
    for (const auto& m : members) EXPECT_TRUE(below.count(m)) << m;
    const json report = test::read_back(c.dir).report;
    EXPECT_GE(members.size() + report["generalization"]["below_pixel"].get<std::size_t>(), below.size());
    EXPECT_GT(members.size(), below.size() * 9 / 10);
    // fewer solids than buildings: the level is an abstraction
    EXPECT_LT(props["members"].size(), below.size());
  });
  EXPECT_GE(inner, 3);
}

TEST(Levels, EveryTileDecodesAndItsMetadataConforms) {
  const City& c = city();
  const auto rb = test::read_back(c.dir);
  for (const auto& e : rb.errors) ADD_FAILURE() << e;
  // every solid a closed shell: blocks whose rings met at a point (10 of 965 on
  // this city) are parted there (stage_generalize: BlocksTouchingAtAPoint...)
  const auto solids = rb.report["generalization"]["solids"].get<std::size_t>();
  EXPECT_GT(solids, 0u);
  EXPECT_EQ(rb.features_not_closed, 0u);
  EXPECT_LE(rb.outline_not_triangle_edges, solids / 50);
  EXPECT_EQ(rb.features_negative_volume, 0u);
}

TEST(Levels, GeometricErrorIsMeasuredAndMonotone) {
  const City& c = city();
  std::set<double> errors;
  walk(c.tileset["root"], [&](const json& t, const json* parent) {
    const double e = t["geometricError"].get<double>();
    if (!t.contains("children")) {
      EXPECT_EQ(e, 0.0);
    } else {
      EXPECT_GT(e, 0.0);
      errors.insert(e);
    }
    if (parent) EXPECT_LE(e, (*parent)["geometricError"].get<double>());
  });
  EXPECT_GT(errors.size(), 1u);  // not a constant
  EXPECT_GE(c.tileset["geometricError"].get<double>(), c.tileset["root"]["geometricError"].get<double>());
}

TEST(Levels, LandmarkIsInEveryLevel) {
  const City& c = city();
  // the root holds every landmark of the city, with geometry
  auto root = read_glb_file(c.dir + "/" + c.tileset["root"]["content"]["uri"].get<std::string>());
  ASSERT_TRUE(root.ok());
  std::set<std::string> landmarks;
  const auto& rp = root.value->properties["properties"];
  for (std::size_t f = 0; f < rp["landmark"].size(); ++f)
    if (!rp["landmark"][f].get<std::string>().empty()) landmarks.insert(rp["source_id"][f].get<std::string>());
  const json report = test::read_back(c.dir).report;
  EXPECT_EQ(landmarks.size(), report["generalization"]["landmark_tier"].get<std::size_t>());
  EXPECT_GE(landmarks.size(), 4u);  // Helsinki has landmarks; each copy has them
  // each one is drawn, by its own source id, in every tile from the root to its leaf
  std::function<void(const json&, std::vector<std::string>&)> visit = [&](const json& t, std::vector<std::string>& path) {
    path.push_back(t["content"]["uri"].get<std::string>());
    if (t.contains("children")) {
      for (const auto& k : t["children"])
        if (!ground_subtree(k)) visit(k, path);
    } else {
      auto leaf = read_glb_file(c.dir + "/" + path.back());
      ASSERT_TRUE(leaf.ok());
      std::vector<std::string> here;
      for (const auto& s : leaf.value->properties["properties"]["source_id"])
        if (landmarks.count(s.get<std::string>())) here.push_back(s.get<std::string>());
      for (const auto& uri : path) {
        auto tile = read_glb_file(c.dir + "/" + uri);
        ASSERT_TRUE(tile.ok());
        const auto& p = tile.value->properties["properties"];
        std::set<uint32_t> drawn(tile.value->primitives[0].feature_ids.begin(), tile.value->primitives[0].feature_ids.end());
        for (const auto& id : here) {
          bool found = false;
          for (std::size_t f = 0; f < p["source_id"].size(); ++f) found = found || (p["source_id"][f] == id && drawn.count(f));
          EXPECT_TRUE(found) << id << " missing from " << uri;
        }
      }
    }
    path.pop_back();
  };
  std::vector<std::string> path;
  visit(c.tileset["root"], path);
}

TEST(Levels, LeavesUnchangedAndRunsByteIdentical) {
  const City& c = city();
  const auto gen = test::files_of(c.dir), flat = test::files_of(c.flat_dir);
  std::size_t leaves = 0;
  for (const auto& [path, bytes] : flat) {
    if (path.rfind("tiles/", 0) != 0) continue;
    ASSERT_TRUE(gen.count(path)) << path;
    EXPECT_EQ(gen.at(path), bytes) << path;
    ++leaves;
  }
  EXPECT_GT(leaves, 4u);
  EXPECT_GT(gen.size(), flat.size());  // plus the inner tiles
  // a second run: every file byte-identical except the report's timings
  const auto again = test::files_of(c.again_dir);
  ASSERT_EQ(again.size(), gen.size());
  for (const auto& [path, bytes] : gen)
    if (path != "report.json") EXPECT_EQ(again.at(path), bytes) << path;
}

int main(int argc, char** argv) {
  const std::string flag = "--tile-city=";
  if (argc == 2 && std::string(argv[1]).rfind(flag, 0) == 0) return tile_city(std::string(argv[1]).substr(flag.size())) ? 0 : 1;
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
