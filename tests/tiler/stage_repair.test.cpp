// repair_footprint: each broken-ring case on ENU rings, checked by property
// (orientation, vertex counts, area), not by a stored answer.
#include <gtest/gtest.h>

#include <algorithm>

#include "../../tiler/src/model/geometry2d.h"
#include "merian/pipeline.h"

using namespace merian;

namespace {

bool has(const std::vector<std::string>& v, const char* s) { return std::find(v.begin(), v.end(), s) != v.end(); }

Ring square(double x, double y, double s, bool ccw = true, bool closed = true) {
  Ring r{{x, y}, {x + s, y}, {x + s, y + s}, {x, y + s}};
  if (!ccw) std::reverse(r.begin(), r.end());
  if (closed) r.push_back(r.front());
  return r;
}

}  // namespace

TEST(Repair, OrientsOuterCcwAndHolesCw) {
  std::vector<std::string> fb;
  auto polys = repair_footprint({square(0, 0, 20, false)}, {square(5, 5, 5, true)}, {}, fb);
  ASSERT_EQ(polys.size(), 1u);
  EXPECT_GT(geo2::signed_area(polys[0].outer), 0);
  ASSERT_EQ(polys[0].holes.size(), 1u);
  EXPECT_LT(geo2::signed_area(polys[0].holes[0]), 0);
  EXPECT_EQ(polys[0].outer.size(), 4u);  // closing vertex dropped
  EXPECT_TRUE(fb.empty());
}

TEST(Repair, ClosesUnclosedRings) {
  std::vector<std::string> fb;
  auto polys = repair_footprint({square(0, 0, 10, true, false)}, {}, {}, fb);
  ASSERT_EQ(polys.size(), 1u);
  EXPECT_EQ(polys[0].outer.size(), 4u);
  EXPECT_TRUE(has(fb, "unclosed_ring"));
}

TEST(Repair, RemovesDuplicateAndCollinearVertices) {
  Ring r{{0, 0}, {0, 0}, {5, 0}, {10, 0}, {10, 0.001}, {10, 10}, {5, 10.000001}, {0, 10}, {0, 0}};
  std::vector<std::string> fb;
  auto polys = repair_footprint({r}, {}, {}, fb);
  ASSERT_EQ(polys.size(), 1u);
  EXPECT_EQ(polys[0].outer.size(), 4u);
  EXPECT_TRUE(has(fb, "duplicate_vertices"));
  EXPECT_NEAR(geo2::signed_area(polys[0].outer), 100, 0.1);
}

TEST(Repair, RemovesSpikes) {
  Ring r{{0, 0}, {10, 0}, {10, 5}, {30, 5}, {10, 5}, {10, 10}, {0, 10}};
  std::vector<std::string> fb;
  auto polys = repair_footprint({r}, {}, {}, fb);
  ASSERT_EQ(polys.size(), 1u);
  EXPECT_EQ(polys[0].outer.size(), 4u);
}

TEST(Repair, DropsZeroAreaRings) {
  std::vector<std::string> fb;
  auto polys = repair_footprint({Ring{{0, 0}, {10, 0}, {20, 0}, {0, 0}}, Ring{{0, 0}, {0, 0}, {0, 0}}}, {}, {}, fb);
  EXPECT_TRUE(polys.empty());
  EXPECT_TRUE(has(fb, "zero_area_ring"));
}

TEST(Repair, SelfIntersectionFallsBackToConvexHull) {
  Ring bowtie{{0, 0}, {10, 10}, {10, 0}, {0, 10}, {0, 0}};
  std::vector<std::string> fb;
  auto polys = repair_footprint({bowtie}, {}, {}, fb);
  ASSERT_EQ(polys.size(), 1u);
  EXPECT_TRUE(has(fb, "self_intersection_convex_hull"));
  EXPECT_NEAR(geo2::signed_area(polys[0].outer), 100, 1e-9);
}

TEST(Repair, DropsHolesTouchingTheShell) {
  std::vector<std::string> fb;
  // hole shares the shell's left edge segment
  auto polys = repair_footprint({square(0, 0, 20)}, {Ring{{0, 5}, {5, 5}, {5, 10}, {0, 10}, {0, 5}}}, {}, fb);
  ASSERT_EQ(polys.size(), 1u);
  EXPECT_TRUE(polys[0].holes.empty());
  EXPECT_TRUE(has(fb, "hole_touching_shell_dropped"));
}

TEST(Repair, DropsHolesOutsideAndOverlapping) {
  std::vector<std::string> fb;
  auto polys = repair_footprint({square(0, 0, 20)}, {square(50, 50, 5), square(2, 2, 6), square(4, 4, 6)}, {}, fb);
  ASSERT_EQ(polys.size(), 1u);
  EXPECT_EQ(polys[0].holes.size(), 1u);
  EXPECT_TRUE(has(fb, "hole_outside_shell_dropped"));
  EXPECT_TRUE(has(fb, "hole_overlapping_hole_dropped"));
}

TEST(Repair, AssignsHolesToTheirOwnOuter) {
  std::vector<std::string> fb;
  auto polys = repair_footprint({square(0, 0, 10), square(100, 0, 10)}, {square(102, 2, 3)}, {}, fb);
  ASSERT_EQ(polys.size(), 2u);
  EXPECT_TRUE(polys[0].holes.empty());
  EXPECT_EQ(polys[1].holes.size(), 1u);
}
