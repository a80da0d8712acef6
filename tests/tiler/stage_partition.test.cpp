// partition + make_tileset: every building in exactly one leaf, split rule,
// tileset structure of docs/tile-format.md.
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <set>

#include "merian/pipeline.h"

using namespace merian;

namespace {

std::vector<Building> scatter(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-500, 500);
  std::vector<Building> bs(n);
  for (int i = 0; i < n; ++i) {
    bs[i].centroid = {u(rng), u(rng)};
    bs[i].footprint = {{{{bs[i].centroid.x, bs[i].centroid.y}, {bs[i].centroid.x + 1, bs[i].centroid.y},
                         {bs[i].centroid.x, bs[i].centroid.y + 1}}, {}}};
    bs[i].height = 5 + i % 17;
  }
  return bs;
}

void walk(const TileNode& n, const std::function<void(const TileNode&)>& f) {
  f(n);
  for (const auto& k : n.children) walk(k, f);
}

}  // namespace

TEST(Partition, EveryBuildingInExactlyOneLeaf) {
  auto bs = scatter(3000, 1);
  bs[5].footprint.clear();  // a geometry-less outline joins a leaf too
  PartitionOptions opt{100, 12};
  const TileNode root = partition(bs, opt);
  std::multiset<uint32_t> seen;
  walk(root, [&](const TileNode& n) {
    if (n.leaf()) {
      EXPECT_LE(n.buildings.size(), 101u);
      EXPECT_TRUE(std::is_sorted(n.buildings.begin(), n.buildings.end()));
      seen.insert(n.buildings.begin(), n.buildings.end());
    } else {
      EXPECT_TRUE(n.buildings.empty());
      for (const auto& k : n.children) {
        EXPECT_EQ(k.level, n.level + 1);
        EXPECT_EQ(k.x / 2, n.x);
        EXPECT_EQ(k.y / 2, n.y);
      }
    }
  });
  EXPECT_EQ(seen.size(), bs.size());
  for (uint32_t i = 0; i < bs.size(); ++i) EXPECT_EQ(seen.count(i), 1u);
}

TEST(Partition, MaxDepthStopsSplitting) {
  auto bs = scatter(50, 2);
  for (auto& b : bs) b.centroid = {1, 1};  // all in one point
  const TileNode root = partition(bs, {4, 3});
  int deepest = 0;
  walk(root, [&](const TileNode& n) { deepest = std::max(deepest, n.level); });
  EXPECT_EQ(deepest, 3);
}

TEST(Tileset, StructureFollowsTheContract) {
  auto bs = scatter(600, 3);
  TileNode root = partition(bs, {100, 12});
  walk(root, [&](const TileNode& n) {
    if (!n.leaf()) return;
    auto& m = const_cast<TileNode&>(n);
    for (uint32_t i : n.buildings) {
      m.bounds.add(Vec3{bs[i].centroid.x, bs[i].centroid.y, 0});
      m.bounds.add(Vec3{bs[i].centroid.x + 1, bs[i].centroid.y + 1, bs[i].height});
      m.max_height = std::max(m.max_height, bs[i].height);
    }
    m.centre = {(m.bounds.lo.x + m.bounds.hi.x) / 2, (m.bounds.lo.y + m.bounds.hi.y) / 2, 0};
  });
  finish_bounds(root);
  Frame f;
  f.enu_to_ecef = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const auto ts = make_tileset(root, f, "test");
  EXPECT_EQ(ts["asset"]["version"], "1.1");
  EXPECT_EQ(ts["geometricError"], ts["root"]["geometricError"]);
  EXPECT_EQ(ts["root"]["transform"].size(), 16u);
  std::function<void(const nlohmann::json&, double)> check = [&](const nlohmann::json& t, double parent_error) {
    ASSERT_TRUE(t.contains("boundingVolume"));
    EXPECT_EQ(t["boundingVolume"]["box"].size(), 12u);
    const double ge = t["geometricError"];
    EXPECT_LE(ge, parent_error);
    EXPECT_EQ(t["refine"], "ADD");
    if (t.contains("children")) {
      EXPECT_FALSE(t.contains("content"));
      EXPECT_GT(ge, 0);
      for (const auto& k : t["children"]) check(k, ge);
    } else {
      EXPECT_EQ(ge, 0);
      EXPECT_TRUE(t["content"]["uri"].get<std::string>().rfind("tiles/", 0) == 0);
    }
  };
  check(ts["root"], 1e9);
}
