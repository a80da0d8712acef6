// Per-building work bounds: the box grid (tiler/src/model/box_grid.h) gives
// the answers of the all-pairs tests it replaces; a 100,000-vertex ring and
// 10,000 holes repair and triangulate; the straight skeleton refuses work
// over its count bounds (skeleton.h) with a reason, the same way every time.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../../tiler/src/model/footprint_cap.h"
#include "../../tiler/src/model/geometry2d.h"
#include "../../tiler/src/model/skeleton.h"
#include "merian/pipeline.h"

using namespace merian;
using namespace merian::geo2;

namespace {

// A random walk of n vertices around a circle: self-crossing for some seeds.
Ring wobbly(std::size_t n, uint32_t seed, double wobble) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-wobble, wobble);
  Ring r;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * static_cast<double>(i) / static_cast<double>(n);
    r.push_back({(50 + d(rng)) * std::cos(a), (50 + d(rng)) * std::sin(a)});
  }
  return r;
}

// The all-pairs answers the grid replaced.
bool crossing_all_pairs(const Ring& r) {
  const std::size_t n = r.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j)
      if (!(i == 0 && j == n - 1) && segments_intersect(r[i], r[(i + 1) % n], r[j], r[(j + 1) % n])) return true;
  return false;
}
bool near_all_pairs(const Ring& p, const Ring& q, double tol) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < q.size(); ++j)
      if (segments_near(p[i], p[(i + 1) % p.size()], q[j], q[(j + 1) % q.size()], tol)) return true;
  return false;
}

Ring square(double x, double y, double s) { return {{x, y}, {x + s, y}, {x + s, y + s}, {x, y + s}, {x, y}}; }

Polygon star(std::size_t n) {
  Polygon p;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * static_cast<double>(i) / static_cast<double>(n);
    const double r = i % 2 ? 35 : 50;
    p.outer.push_back({std::round(r * std::cos(a) * 1e6) / 1e6, std::round(r * std::sin(a) * 1e6) / 1e6});
  }
  return p;
}

}  // namespace

TEST(BoxGrid, AnswersAsAllPairs) {
  int crossing = 0, near = 0;
  for (uint32_t seed = 1; seed <= 60; ++seed) {
    // wobbles from none (simple) to large (crossing); sizes above kDirectPairs
    const Ring r = wobbly(40 + seed * 7, seed, 0.02 * seed);
    const bool want = crossing_all_pairs(r);
    crossing += want;
    EXPECT_EQ(ring_crossing(r), want ? Meet::yes : Meet::no) << "seed " << seed;
    Ring q = wobbly(30 + seed, seed + 1000, 0.5);
    for (auto& v : q) v.x *= 0.98, v.y *= 0.98;  // inside r, about a metre off
    const double tol = 0.05 * seed;
    const bool near_want = near_all_pairs(r, q, tol);
    near += near_want;
    EXPECT_EQ(rings_near(r, q, tol), near_want ? Meet::yes : Meet::no) << "seed " << seed;
  }
  // both answers occur, so the comparison above checks something
  EXPECT_GT(crossing, 0);
  EXPECT_LT(crossing, 60);
  EXPECT_GT(near, 0);
  EXPECT_LT(near, 60);
}

TEST(BoxGrid, RefusesPastItsBudget) {
  BoxGrid grid(1.0, 1000);
  for (uint32_t i = 0; i < 2000; ++i) grid.insert({0, 0, 0.5, 0.5}, i);  // all in one cell
  int seen = 0;
  grid.query({0, 0, 1, 1}, [&](uint32_t) { return ++seen, false; });
  EXPECT_TRUE(grid.over_budget());
  EXPECT_LT(seen, 2000);
}

// Issue: a 100,000-vertex ring took 44 s (all-pairs simplicity test, then
// CGAL's CDT fed along the ring) and 10,000 holes 55 s (every hole against
// every hole). Both now repair with no fallback and triangulate fully; the
// ctest timeout is the bound this checks.
TEST(WorkBounds, HugeRingAndManyHolesRepairAndTriangulate) {
  Ring ring;
  const std::size_t n = 100000;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * static_cast<double>(i) / static_cast<double>(n), r = 200 + (i % 2) * 0.5;
    ring.push_back({r * std::cos(a), r * std::sin(a)});
  }
  ring.push_back(ring.front());  // closed, as readers give rings
  std::vector<std::string> fallbacks;
  auto polys = repair_footprint({ring}, {}, RepairOptions{}, fallbacks);
  ASSERT_EQ(polys.size(), 1u);
  EXPECT_EQ(polys[0].outer.size(), n);
  EXPECT_TRUE(fallbacks.empty());
  std::vector<uint32_t> tris;
  ASSERT_TRUE(triangulate_polygon(polys[0], tris));
  EXPECT_EQ(tris.size(), 3 * (n - 2));

  std::vector<Ring> holes;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) holes.push_back(square(5 + 10 * i, 5 + 10 * j, 2));
  holes.push_back(square(5.5, 5.5, 1));     // inside the first hole: dropped
  holes.push_back(square(-5, -5, 20));      // over the shell's corner: dropped
  auto with_holes = repair_footprint({square(0, 0, 1000)}, holes, RepairOptions{}, fallbacks);
  ASSERT_EQ(with_holes.size(), 1u);
  EXPECT_EQ(with_holes[0].holes.size(), 10000u);
  EXPECT_EQ(fallbacks, (std::vector<std::string>{"hole_overlapping_hole_dropped", "hole_outside_shell_dropped"}));
  tris.clear();
  ASSERT_TRUE(triangulate_polygon(with_holes[0], tris));
  EXPECT_EQ(tris.size(), 3 * (4 + 40000 + 2 * 10000 - 2));
}

// Issue: the 2,000 ms wall-clock bound turned roofs flat on a busy machine.
// The bounds are counts: each refusal is `bounded` with its reason, and the
// same polygon gets the same answer every time.
TEST(WorkBounds, SkeletonRefusesByCountsNotByTheClock) {
  struct Case {
    std::size_t n;
    SkeletonStatus want;
    std::string why;
  };
  for (const Case& c : {Case{60, SkeletonStatus::ok, ""},
                        Case{1200, SkeletonStatus::bounded, "over the skeleton bound of 50000 events"},
                        Case{2400, SkeletonStatus::bounded, "1200 reflex of 2400 vertices, over the skeleton bound of 2000000 split tests"},
                        Case{6000, SkeletonStatus::bounded, "6000 vertices, over the skeleton bound of 5000"}}) {
    SCOPED_TRACE(c.n);
    const Polygon p = star(c.n);
    for (int run = 0; run < 2; ++run) {
      Skeleton sk;
      std::string why;
      long events = 0;
      EXPECT_EQ(compute_skeleton(p, sk, why, &events), c.want);
      EXPECT_EQ(why, c.why);
      if (c.want == SkeletonStatus::ok) {
        EXPECT_EQ(sk.faces.size(), c.n);
      }
    }
  }
}

// Issue: a 10^6-vertex ring took minutes in the later stages (linear, but
// long). Over kMaxFootprintVertices a footprint is simplified to the cap
// (Visvalingam–Whyatt) and repaired again: the result is under the cap,
// still a simple polygon of about the same area, and the same every time.
TEST(WorkBounds, VertexCapSimplifiesToTheCapTheSameWayEveryTime) {
  std::vector<std::string> fallbacks;
  // 200,000 vertices around a circle, radii alternating 200 m and 200.5 m
  Ring big;
  for (std::size_t i = 0; i < 200000; ++i) {
    const double a = 2 * M_PI * static_cast<double>(i) / 200000.0, r = 200 + (i % 2) * 0.5;
    big.push_back({r * std::cos(a), r * std::sin(a)});
  }
  big.push_back(big.front());
  const auto polys = repair_footprint({big}, {}, RepairOptions{}, fallbacks);
  ASSERT_EQ(polys.size(), 1u);
  ASSERT_GT(footprint_vertices(polys), kMaxFootprintVertices);
  const auto [outers, inners] = simplify_to_vertex_cap(polys, kMaxFootprintVertices);
  ASSERT_EQ(outers.size(), 1u);
  EXPECT_TRUE(inners.empty());
  EXPECT_EQ(outers[0].size(), kMaxFootprintVertices + 1);  // closed: the first vertex again
  const auto again = simplify_to_vertex_cap(polys, kMaxFootprintVertices);
  ASSERT_EQ(again.first.size(), 1u);
  ASSERT_EQ(again.first[0].size(), outers[0].size());
  for (std::size_t i = 0; i < outers[0].size(); ++i)
    ASSERT_TRUE(again.first[0][i].x == outers[0][i].x && again.first[0][i].y == outers[0][i].y) << i;
  std::vector<std::string> fb2;
  const auto capped = repair_footprint(outers, inners, RepairOptions{}, fb2);
  ASSERT_EQ(capped.size(), 1u);
  EXPECT_LE(footprint_vertices(capped), kMaxFootprintVertices);
  EXPECT_EQ(ring_crossing(capped[0].outer), Meet::no);
  EXPECT_NEAR(signed_area(capped[0].outer) / signed_area(polys[0].outer), 1.0, 0.002);

  // 10,000 holes of 4 vertices: not even a triangle each fits, so the holes
  // of least area go first; the shell stays
  std::vector<Ring> holes;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) holes.push_back(square(5 + 10 * i, 5 + 10 * j, (i + j) % 3 == 0 ? 3 : 2));
  const auto holed = repair_footprint({square(0, 0, 1000)}, holes, RepairOptions{}, fallbacks);
  ASSERT_EQ(holed[0].holes.size(), 10000u);
  const auto [o2, i2] = simplify_to_vertex_cap(holed, kMaxFootprintVertices);
  ASSERT_EQ(o2.size(), 1u);
  EXPECT_EQ(o2[0].size(), 5u);
  std::size_t n = o2[0].size() - 1;
  for (const auto& h : i2) n += h.size() - 1;
  EXPECT_LE(n, kMaxFootprintVertices);
  EXPECT_EQ(i2.size(), kMaxFootprintVertices / 3 - 1);  // cap / 3 rings, the shell one of them
  for (const auto& h : i2) EXPECT_GE(std::fabs(signed_area(h)), 4.5 - 1e-6);  // of the 3 m squares (9 m², 4.5 as triangles)
}
