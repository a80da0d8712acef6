// `merian-tiler replicate` (src/io/replicate_osm.cpp) and the street network
// read_osm passes on: N × N copies with distinct ids, every building and
// street of the extract in each copy, copies side by side.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "merian/pipeline.h"
#include "run_helpers.h"

using namespace merian;

TEST(ReadOsm, ReadsTheStreetNetwork) {
  auto r = read_osm(MERIAN_HELSINKI_PBF);
  ASSERT_TRUE(r.ok());
  std::set<std::string> kinds;
  for (const auto& l : r.value->lines) {
    kinds.insert(l.kind.substr(0, l.kind.find('=')));
    EXPECT_GE(l.points.size(), 2u);
  }
  EXPECT_GT(r.value->lines.size(), 100u);
  EXPECT_TRUE(kinds.count("highway"));
  // footways and service roads cut blocks: they are read as ground lines, never as cell borders
  std::size_t footways = 0;
  for (const auto& l : r.value->lines)
    if (l.kind == "highway=footway") {
      EXPECT_FALSE(l.cell_border) << l.source_id;
      ++footways;
    }
  EXPECT_GT(footways, 0u);
}

TEST(Replicate, CopiesTheExtractNByNWithNewIds) {
  const std::string dir = test::fresh_dir("replicate");
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/city.osm.pbf";
  auto st = replicate_osm(MERIAN_HELSINKI_PBF, out, ReplicateOptions{2, 0.05});
  ASSERT_TRUE(st.ok()) << st.errors.front();
  auto one = read_osm(MERIAN_HELSINKI_PBF), four = read_osm(out);
  ASSERT_TRUE(one.ok() && four.ok());
  EXPECT_EQ(four.value->buildings.size(), 4 * one.value->buildings.size());
  EXPECT_EQ(four.value->incomplete.size(), 4 * one.value->incomplete.size());
  EXPECT_EQ(four.value->lines.size(), 4 * one.value->lines.size());
  std::set<std::string> ids;
  double lon0 = 1e9, lon1 = -1e9;
  for (const auto& b : four.value->buildings) {
    ids.insert(b.source_id);
    for (const auto& p : b.outers[0]) lon0 = std::min(lon0, p.lon), lon1 = std::max(lon1, p.lon);
  }
  EXPECT_EQ(ids.size(), four.value->buildings.size());
  double o0 = 1e9, o1 = -1e9;
  for (const auto& b : one.value->buildings)
    for (const auto& p : b.outers[0]) o0 = std::min(o0, p.lon), o1 = std::max(o1, p.lon);
  EXPECT_GT(lon1 - lon0, 2 * (o1 - o0));  // two copies across, with a gap
  EXPECT_LT(lon1 - lon0, 2.2 * (o1 - o0) + 1e-3);
  EXPECT_FALSE(replicate_osm(MERIAN_HELSINKI_PBF, out, ReplicateOptions{0, 0}).ok());
  EXPECT_FALSE(replicate_osm(dir + "/missing.osm.pbf", out, ReplicateOptions{2, 0}).ok());
}
