// The ground (merian/ground.h): the plane, bilinear heights, "is there data",
// and the exact extremes under a footprint against dense sampling.
#include <gtest/gtest.h>

#include <cmath>

#include "merian/ground.h"

using namespace merian;

namespace {

Ground grid(int nx, int ny, double spacing, double (*f)(int, int)) {
  Ground g;
  g.x0 = -5, g.y0 = 3, g.spacing = spacing, g.nx = nx, g.ny = ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) g.heights.push_back(float(f(i, j))), g.measured.push_back(1);
  return g;
}

// An irregular but reproducible relief (no symmetry a wrong formula could hide behind).
double bumpy(int i, int j) { return std::fmod(i * 37.0 + j * 91.0 + i * j * 13.0, 23.0) - 4.0; }

Polygon square(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

bool in(const Polygon& p, double x, double y) {
  auto inside = [&](const Ring& r) {
    bool c = false;
    for (std::size_t i = 0, n = r.size(), j = n - 1; i < n; j = i++)
      if ((r[i].y > y) != (r[j].y > y) && x < (r[j].x - r[i].x) * (y - r[i].y) / (r[j].y - r[i].y) + r[i].x) c = !c;
    return c;
  };
  if (!inside(p.outer)) return false;
  for (const auto& h : p.holes)
    if (inside(h)) return false;
  return true;
}

}  // namespace

TEST(Ground, FlatIsThePlane) {
  Ground g;
  EXPECT_TRUE(g.flat());
  EXPECT_EQ(ground_height(g, 123, -456), 0);
  g.plane = 7.5;
  EXPECT_EQ(ground_height(g, 1e5, 1e5), 7.5);
  EXPECT_FALSE(ground_has_data(g, 0, 0));
  const GroundRange r = ground_range(g, {square(0, 0, 10, 10)});
  EXPECT_EQ(r.lo, 7.5);
  EXPECT_EQ(r.hi, 7.5);
  EXPECT_FALSE(r.measured);
}

TEST(Ground, BilinearBetweenNodesAndClampedOutside) {
  // one cell: h = 10 (u + v - 2uv), the saddle
  Ground g = grid(2, 2, 10, [](int i, int j) { return (i + j) % 2 ? 10.0 : 0.0; });
  EXPECT_NEAR(ground_height(g, -5, 3), 0, 1e-12);
  EXPECT_NEAR(ground_height(g, 5, 3), 10, 1e-12);
  EXPECT_NEAR(ground_height(g, 0, 8), 5, 1e-12);  // centre
  EXPECT_NEAR(ground_height(g, 0, 3), 5, 1e-12);  // middle of the lower edge
  // outside: the border's height, continued
  EXPECT_NEAR(ground_height(g, 0, -100), 5, 1e-12);
  EXPECT_NEAR(ground_height(g, 500, 13), 0, 1e-12);
  EXPECT_TRUE(ground_has_data(g, 0, 8));
  EXPECT_FALSE(ground_has_data(g, 0, -100));
}

TEST(Ground, HasDataNeedsAllFourNodesMeasured) {
  Ground g = grid(3, 2, 10, bumpy);
  g.measured[2] = 0;  // node (2, 0)
  EXPECT_TRUE(ground_has_data(g, 0, 8));   // cell (0, 0)
  EXPECT_FALSE(ground_has_data(g, 10, 8)); // cell (1, 0) uses node (2, 0)
}

TEST(Ground, RangeFindsTheMaximumInsideAnEdge) {
  // h = 10 (u + v - 2uv) rises to about 5 in the middle of the cell, while
  // the thin triangle's vertices lie at 1.8 to 2.6: along its edge from
  // (0.9, 0.9) to (0.1, 0.2), h = 10 (0.18 + 1.2 t - 1.12 t²), highest at t = 1.2 / 2.24
  Ground g = grid(2, 2, 10, [](int i, int j) { return (i + j) % 2 ? 10.0 : 0.0; });
  Polygon tri{{{-4, 4}, {4, 12}, {-4, 5}}, {}};
  const GroundRange r = ground_range(g, {tri});
  EXPECT_NEAR(r.hi, 10 * (0.18 + 1.44 / 4.48), 1e-9);
  EXPECT_NEAR(r.lo, 1.8, 1e-9);
  EXPECT_TRUE(r.measured);
}

TEST(Ground, RangeMatchesDenseSampling) {
  Ground g = grid(12, 9, 4, bumpy);
  Polygon courtyard = square(-2.3, 4.1, 31.7, 29.9);
  courtyard.holes.push_back({{5.2, 9.7}, {5.2, 21.1}, {20.6, 21.1}, {20.6, 9.7}});  // clockwise
  Polygon slanted{{{33.1, 3.5}, {40.2, 12.6}, {36.3, 34.8}, {30.6, 20.2}}, {}};
  for (const auto& fp : std::vector<std::vector<Polygon>>{{courtyard}, {slanted}, {courtyard, slanted}}) {
    const GroundRange r = ground_range(g, fp);
    double lo = 1e300, hi = -1e300;
    for (double y = 3; y <= 36; y += 0.05)
      for (double x = -5; x <= 41; x += 0.05)
        for (const auto& p : fp)
          if (in(p, x, y)) {
            const double h = ground_height(g, x, y);
            lo = std::min(lo, h), hi = std::max(hi, h);
          }
    // the exact extremes bound the samples and are within a sampling step of them
    EXPECT_LE(r.lo, lo + 1e-9);
    EXPECT_GE(r.hi, hi - 1e-9);
    EXPECT_GT(r.lo, lo - 0.5);
    EXPECT_LT(r.hi, hi + 0.5);
  }
}

TEST(Ground, RangeOfAnEmptyFootprintIsThePlane) {
  Ground g = grid(3, 3, 10, bumpy);
  g.plane = -2;
  const GroundRange r = ground_range(g, {});
  EXPECT_EQ(r.lo, -2);
  EXPECT_FALSE(r.measured);
}
