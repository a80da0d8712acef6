// Two-slope and curved roofs (tiler/src/model/roofs_curved.cpp): mansard,
// gambrel, dome, onion. Each is one closed solid inside its footprint's prism,
// reaching the building's height and never above it, with the profile asked for;
// footprints the shape cannot take fall back (recorded).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "../../tiler/src/model/geometry2d.h"
#include "merian/pipeline.h"
#include "test_meshes.h"

using namespace merian;

namespace {

Building house(Polygon fp, std::string shape, double h = 10, double roof_h = 4) {
  Building b;
  b.footprint = {std::move(fp)};
  b.height = h;
  b.roof.shape = std::move(shape);
  b.roof.height = roof_h;
  b.area = geo2::signed_area(b.footprint[0].outer);
  return b;
}
Polygon rect(double w, double d) { return {{{0, 0}, {w, 0}, {w, d}, {0, d}}, {}}; }
Polygon ngon(int n, double radius) {
  Polygon p;
  for (int i = 0; i < n; ++i) p.outer.push_back({radius * std::cos(2 * M_PI * i / n), radius * std::sin(2 * M_PI * i / n)});
  return p;
}

struct Built {
  Mesh mesh;
  RoofOutcome outcome;
  std::vector<Vec3> roof;            // roof vertices, ENU
  std::set<long> roof_planes;        // distinct roof normals (rounded, hashed)
  double max_z = -1e30, max_wall_z = -1e30;
};

Built build(const Building& b) {
  RoofOptions opt;
  opt.skeleton_workers = 0;
  Built r;
  EXPECT_TRUE(build_lod2(b, {0, 0, 0}, 0, opt, r.mesh, r.outcome));
  const auto cc = test::check_closed(r.mesh.positions, r.mesh.feature_ids, r.mesh.indices);
  EXPECT_EQ(cc.edges_not_twice, 0u);
  EXPECT_EQ(cc.edges_same_direction, 0u);
  EXPECT_GT(cc.volume, 0);
  for (std::size_t v = 0; v < r.mesh.vertex_count(); ++v) {
    const float* p = &r.mesh.positions[3 * v];
    const float* n = &r.mesh.normals[3 * v];
    const Vec3 q{p[0], -p[2], p[1]};
    r.max_z = std::max(r.max_z, q.z);
    bool in = geo2::inside(b.footprint[0].outer, {q.x, q.y});
    const Ring& o = b.footprint[0].outer;
    for (std::size_t i = 0; i < o.size(); ++i) in = in || geo2::point_segment_distance2({q.x, q.y}, o[i], o[(i + 1) % o.size()]) < 1e-8;
    EXPECT_TRUE(in) << "vertex outside the footprint";
    if (r.mesh.surfaces[v] == uint8_t(Surface::roof)) {
      EXPECT_GT(n[1], 0.0f);
      r.roof.push_back(q);
      r.roof_planes.insert(std::lround(n[0] * 1000) * 4000000 + std::lround(n[1] * 1000) * 2000 + std::lround(n[2] * 1000));
    } else if (r.mesh.surfaces[v] == uint8_t(Surface::wall)) {
      r.max_wall_z = std::max(r.max_wall_z, q.z);
    }
  }
  EXPECT_LE(r.max_z, b.height + 1e-4);
  return r;
}

bool noted(const RoofOutcome& o, const char* f) { return std::find(o.fallbacks.begin(), o.fallbacks.end(), f) != o.fallbacks.end(); }

// roof vertices at height z (within 1 mm)
std::size_t at_height(const Built& r, double z) {
  return std::count_if(r.roof.begin(), r.roof.end(), [&](const Vec3& v) { return std::fabs(v.z - z) < 1e-3; });
}

}  // namespace

TEST(RoofsCurved, MansardIsHippedWithASteepLowerSlope) {
  const Built r = build(house(rect(12, 6), "mansard"));
  EXPECT_EQ(r.outcome.method, "skeleton");
  EXPECT_TRUE(r.outcome.fallbacks.empty());
  EXPECT_EQ(r.roof_planes.size(), 8u);  // four hips, each broken once
  EXPECT_NEAR(r.max_z, 10, 1e-4);
  EXPECT_NEAR(r.max_wall_z, 6, 1e-4);  // walls stop at the eaves
  EXPECT_GE(at_height(r, 6 + 0.7 * 4), 4u);  // the break: 0.7 of the roof height...
  // ...0.3 of the 3 m run in from the walls: the break ring is the rectangle inset 0.9 m
  for (const Vec3& v : r.roof)
    if (std::fabs(v.z - 8.8) < 1e-3)
      EXPECT_NEAR(std::min({v.x, 12 - v.x, v.y, 6 - v.y}), 0.9, 1e-6) << v.x << " " << v.y;
}

TEST(RoofsCurved, GambrelIsGabledWithTwoSlopes) {
  const Built r = build(house(rect(12, 6), "gambrel"));
  EXPECT_EQ(r.outcome.method, "gable");
  EXPECT_TRUE(r.outcome.fallbacks.empty());
  EXPECT_EQ(r.roof_planes.size(), 4u);
  EXPECT_NEAR(r.max_z, 10, 1e-4);
  EXPECT_NEAR(r.max_wall_z, 10, 1e-4);  // gable walls up to the ridge, with the break in their top
  EXPECT_GE(at_height(r, 8.8), 4u);
  // concave footprints: the skeleton gabled roof, broken the same way
  const Built l = build(house({{{0, 0}, {20, 0}, {20, 8}, {8, 8}, {8, 20}, {0, 20}}, {}}, "gambrel"));
  EXPECT_EQ(l.outcome.method, "skeleton");
  EXPECT_GE(at_height(l, 8.8), 4u);
}

TEST(RoofsCurved, DomeFollowsAQuarterCircle) {
  const Built r = build(house(ngon(24, 6), "dome"));
  EXPECT_EQ(r.outcome.method, "revolution");
  EXPECT_TRUE(r.outcome.fallbacks.empty());
  EXPECT_NEAR(r.max_z, 10, 1e-4);
  // at half the radius the dome is h·√3/2 above the eaves; at 0.9 of it, h·√(1 − 0.81)
  const double radius = 6;  // of the polygon's vertices (the rings scale them)
  std::size_t half = 0;
  for (const Vec3& v : r.roof) {
    const double d = std::hypot(v.x, v.y) / radius, want = 6 + 4 * std::sqrt(std::max(0.0, 1 - d * d));
    if (d < 0.999) EXPECT_NEAR(v.z, want, 1e-3) << "at " << d << " of the radius";  // (√ is steep at the eaves)
    else EXPECT_NEAR(v.z, 6, 1e-4);
    half += std::fabs(d - 0.5) < 1e-6;
  }
  EXPECT_GT(half, 0u);
  EXPECT_GE(r.roof_planes.size(), 24u * 12 - 24);
}

TEST(RoofsCurved, DomeWithoutRoofHeightIsAHemisphere) {
  const Built r = build(house(ngon(32, 5), "dome", 20, 0));
  EXPECT_EQ(r.outcome.method, "revolution");
  EXPECT_NEAR(r.max_wall_z, 20 - 5 * std::cos(M_PI / 32), 1e-3);  // 45° over the centre–edge distance
}

TEST(RoofsCurved, OnionIsABulbToAPoint) {
  const Built r = build(house(ngon(16, 4), "onion", 12, 6));
  EXPECT_EQ(r.outcome.method, "revolution");
  EXPECT_NEAR(r.max_z, 12, 1e-4);
  // full near the eaves (steep), thin near the top (concave neck)
  for (const Vec3& v : r.roof) {
    const double d = std::hypot(v.x, v.y) / 4, h = (v.z - 6) / 6;
    if (h > 0.05 && h < 0.2) EXPECT_GT(d, 0.95);
    if (h > 0.85) EXPECT_LT(d, 0.1);
  }
}

TEST(RoofsCurved, FootprintsTheShapeCannotTakeFallBack) {
  // a courtyard: no revolution (hole), no pyramid (hole) → the hipped skeleton, approximated
  Polygon yard{{{0, 0}, {30, 0}, {30, 30}, {0, 30}}, {{{10, 10}, {10, 20}, {20, 20}, {20, 10}}}};
  for (const char* shape : {"dome", "onion"}) {
    const Built r = build(house(yard, shape));
    EXPECT_EQ(r.outcome.method, "skeleton") << shape;
    EXPECT_TRUE(noted(r.outcome, "roof_shape_approximated")) << shape;
  }
  // mansard and gambrel over a courtyard still break (the skeleton faces are convex there)
  const Built m = build(house(yard, "mansard"));
  EXPECT_EQ(m.outcome.method, "skeleton");
  // a comb, not star-shaped from its centroid: a dome falls back too
  const Built c = build(house({{{0, 0}, {30, 0}, {30, 20}, {26, 20}, {26, 4}, {22, 4}, {22, 20}, {18, 20}, {18, 4},
                                {14, 4}, {14, 20}, {10, 20}, {10, 4}, {6, 4}, {6, 20}, {0, 20}}, {}}, "dome"));
  EXPECT_NE(c.outcome.method, "revolution");
  EXPECT_TRUE(noted(c.outcome, "roof_shape_approximated"));
}

TEST(RoofsCurved, RoundIsABarrelVaultAlongTheRidge) {
  const Built r = build(house(rect(12, 6), "round"));
  EXPECT_EQ(r.outcome.method, "barrel");
  EXPECT_TRUE(r.outcome.fallbacks.empty());
  EXPECT_NEAR(r.max_z, 10, 1e-4);
  EXPECT_NEAR(r.max_wall_z, 10, 1e-4);  // the end walls arch up to the crown
  EXPECT_EQ(r.roof_planes.size(), 12u);
  // ridge along the 12 m edge: a half ellipse across the 6 m (3 m half width, 4 m rise)
  std::size_t half = 0;
  for (const Vec3& v : r.roof) {
    const double s = (v.y - 3) / 3;
    EXPECT_NEAR(v.z, 6 + 4 * std::sqrt(std::max(0.0, 1 - s * s)), 1e-3) << v.y;
    half += std::fabs(std::fabs(s) - 0.5) < 1e-6;
  }
  EXPECT_GT(half, 0u);  // 60°: at half the half width, √3/2 of the rise
  // across turns the vault
  Building b = house(rect(12, 6), "round");
  b.roof.orientation = "across";
  for (const Vec3& v : build(b).roof) {
    const double s = (v.x - 6) / 6;
    EXPECT_NEAR(v.z, 6 + 4 * std::sqrt(std::max(0.0, 1 - s * s)), 1e-3) << v.x;
  }
  // concave: the gabled skeleton roof, approximated
  const Built l = build(house({{{0, 0}, {20, 0}, {20, 8}, {8, 8}, {8, 20}, {0, 20}}, {}}, "round"));
  EXPECT_EQ(l.outcome.method, "skeleton");
  EXPECT_TRUE(noted(l.outcome, "roof_shape_approximated"));
}
