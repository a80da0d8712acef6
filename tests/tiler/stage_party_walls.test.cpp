// Party walls (tiler/src/model/party_walls.cpp): row houses get their gable
// ridge from party wall to party wall; detached houses, outlines over their own
// parts and mere corner touches keep the OSM default (along the longest edge).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "merian/pipeline.h"

using namespace merian;

namespace {

Polygon rect(double x, double y, double w, double d) { return {{{x, y}, {x + w, y}, {x + w, y + d}, {x, y + d}}, {}}; }

Building house(const Polygon& p, std::string id, double h = 10, double roof_h = 4) {
  Building b;
  b.source_id = std::move(id);
  b.footprint = {p};
  b.height = h;
  b.roof.shape = "gabled";
  b.roof.height = roof_h;
  double a = 0;
  for (std::size_t i = 0; i < p.outer.size(); ++i) {
    const Vec2& u = p.outer[i];
    const Vec2& v = p.outer[(i + 1) % p.outer.size()];
    a += 0.5 * (u.x * v.y - v.x * u.y);
  }
  b.area = a;
  return b;
}

bool has(const Building& b) { return b.roof.party_ridge.x != 0 || b.roof.party_ridge.y != 0; }

// The ridge direction of the gabled solid build_lod2 makes: east–west if its
// roof faces' normals have no east component (glTF x east, z = -north).
enum class Ridge { east_west, north_south, other };
Ridge ridge(const Building& b, RoofOutcome& oc) {
  RoofOptions opt;
  opt.skeleton_workers = 0;
  Mesh m;
  EXPECT_TRUE(build_lod2(b, {0, 0, 0}, 0, opt, m, oc));
  float ex = 0, nz = 0;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    if (m.surfaces[v] != uint8_t(Surface::roof)) continue;
    ex = std::max(ex, std::fabs(m.normals[3 * v])), nz = std::max(nz, std::fabs(m.normals[3 * v + 2]));
  }
  if (ex < 1e-6f && nz > 0.1f) return Ridge::east_west;
  if (nz < 1e-6f && ex > 0.1f) return Ridge::north_south;
  return Ridge::other;
}

}  // namespace

TEST(PartyWalls, RowHousesRunTheRidgeFromPartyWallToPartyWall) {
  // three 6 m wide, 10 m deep houses in a row (east–west): party walls north–south
  std::vector<Building> bs = {house(rect(0, 0, 6, 10), "a"), house(rect(6, 0, 6, 10), "b"),
                              house(rect(12.05, 0.1, 6, 10), "c")};  // a 5 cm gap, 10 cm offset: still a party wall
  EXPECT_EQ(find_party_walls(bs), 3);
  for (const auto& b : bs) {
    ASSERT_TRUE(has(b)) << b.source_id;
    EXPECT_NEAR(std::fabs(b.roof.party_ridge.x), 1, 1e-6) << b.source_id;  // ridge east–west
    EXPECT_NEAR(b.roof.party_ridge.y, 0, 1e-6);
  }
  // the gabled roof follows: ridge across the longest edge, gables on the party walls
  RoofOutcome oc;
  EXPECT_EQ(ridge(bs[1], oc), Ridge::east_west);
  EXPECT_EQ(oc.method, "gable");
  EXPECT_NE(std::find(oc.fallbacks.begin(), oc.fallbacks.end(), "ridge_from_party_walls"), oc.fallbacks.end());
  // tagged orientation wins
  bs[1].roof.orientation = "along";
  EXPECT_EQ(ridge(bs[1], oc), Ridge::north_south);
  EXPECT_TRUE(oc.fallbacks.empty());
}

TEST(PartyWalls, DetachedHousesOutlinesAndCornersHaveNone) {
  std::vector<Building> bs = {
      house(rect(0, 0, 6, 10), "detached"),
      house(rect(6.5, 0, 6, 10), "gap 0.5 m"),               // too far
      house(rect(12.5, 10, 6, 10), "corner"),                // touches "gap" at a corner only
      house(rect(100, 0, 20, 10), "outline"),                // an outline and its part: same side, same direction
      house(rect(100, 0, 8, 10), "part"),
      house(rect(200, 0, 6, 10), "short a"), house(rect(206, 9.2, 6, 10), "short b"),  // 0.8 m in common
  };
  bs[4].is_part = true;
  find_party_walls(bs);
  for (const auto& b : bs) EXPECT_FALSE(has(b)) << b.source_id;
  RoofOutcome oc;
  EXPECT_EQ(ridge(bs[0], oc), Ridge::north_south);  // along the longest edge
  EXPECT_TRUE(oc.fallbacks.empty());
}

TEST(PartyWalls, TheLongestDirectionWinsAndOrderDoesNotMatter) {
  // a corner house: 10 m party wall to the east, 4 m to the north
  auto make = [] {
    return std::vector<Building>{house(rect(0, 0, 8, 10), "corner"), house(rect(8, 0, 6, 10), "east"),
                                 house(rect(0, 10, 4, 6), "north")};
  };
  std::vector<Building> a = make(), b = make();
  std::reverse(b.begin(), b.end());
  find_party_walls(a);
  find_party_walls(b);
  ASSERT_TRUE(has(a[0]));
  EXPECT_NEAR(std::fabs(a[0].roof.party_ridge.x), 1, 1e-6);  // perpendicular to the east wall
  EXPECT_EQ(a[0].roof.party_ridge.x, b[2].roof.party_ridge.x);
  EXPECT_EQ(a[0].roof.party_ridge.y, b[2].roof.party_ridge.y);
}

TEST(PartyWalls, PlausibleRoofOfATerracedHouseIsGabledAcross) {
  std::vector<Building> bs = {house(rect(0, 0, 6, 7), "a"), house(rect(6, 0, 6, 7), "b")};
  for (auto& b : bs) b.roof.shape.clear(), b.building = "house";
  find_party_walls(bs);
  RoofOptions opt;
  opt.skeleton_workers = 0;
  opt.default_shape = "plausible";
  Mesh m;
  RoofOutcome oc;
  ASSERT_TRUE(build_lod2(bs[0], {0, 0, 0}, 0, opt, m, oc));
  EXPECT_EQ(oc.method, "gable");  // not elongated: hipped without the party wall
  EXPECT_NE(std::find(oc.fallbacks.begin(), oc.fallbacks.end(), "ridge_from_party_walls"), oc.fallbacks.end());
}
