// LoD2 roofs (tiler/src/model/roofs*): every shape on rectangles, concave
// footprints and courtyards gives one closed, consistently oriented solid
// per polygon, never above the given height or outside the footprint, with
// surfaces tagged and the roof's creases in the edge set.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "../../tiler/src/model/geometry2d.h"
#include "../../tiler/src/model/roofs_internal.h"
#include "merian/pipeline.h"
#include "test_meshes.h"

using namespace merian;

namespace {

Building house(std::vector<Polygon> fp, std::string shape, double h = 10, double roof_h = 4) {
  Building b;
  b.footprint = std::move(fp);
  b.height = h;
  b.roof.shape = std::move(shape);
  b.roof.height = roof_h;
  for (const auto& p : b.footprint) b.area += geo2::signed_area(p.outer);
  return b;
}

Polygon rect(double w, double d, double x = 0, double y = 0) { return {{{x, y}, {x + w, y}, {x + w, y + d}, {x, y + d}}, {}}; }
Polygon ell() { return {{{0, 0}, {20, 0}, {20, 8}, {8, 8}, {8, 20}, {0, 20}}, {}}; }
Polygon courtyard() { return {{{0, 0}, {30, 0}, {30, 30}, {0, 30}}, {{{10, 10}, {10, 20}, {20, 20}, {20, 10}}}}; }

struct Built {
  Mesh mesh;
  RoofOutcome outcome;
  test::ClosedCheck closed;
  std::set<std::array<int, 3>> roof_normals;  // distinct roof face normals (rounded)
  float max_y = -1e30f, max_wall_y = -1e30f;
};

Built build(const Building& b, RoofOptions opt = {}) {
  opt.skeleton_workers = 0;
  Built r;
  EXPECT_TRUE(build_lod2(b, {0, 0, 0}, 3, opt, r.mesh, r.outcome));
  r.closed = test::check_closed(r.mesh.positions, r.mesh.feature_ids, r.mesh.indices);
  EXPECT_EQ(r.mesh.surfaces.size(), r.mesh.vertex_count());
  for (std::size_t v = 0; v < r.mesh.vertex_count(); ++v) {
    const float* n = &r.mesh.normals[3 * v];
    const float y = r.mesh.positions[3 * v + 1];
    r.max_y = std::max(r.max_y, y);
    const auto s = static_cast<Surface>(r.mesh.surfaces[v]);
    if (s == Surface::roof) {
      EXPECT_GT(n[1], 0.05f);
      r.roof_normals.insert({int(std::lround(n[0] * 100)), int(std::lround(n[1] * 100)), int(std::lround(n[2] * 100))});
    } else if (s == Surface::wall) {
      EXPECT_NEAR(n[1], 0.0f, 1e-6f);
      r.max_wall_y = std::max(r.max_wall_y, y);
    } else {
      EXPECT_EQ(n[1], -1.0f);
    }
    // inside the footprint's prism (glTF: x east, z = -north)
    bool in = false;
    for (const auto& p : b.footprint) {
      const Vec2 q{r.mesh.positions[3 * v], -r.mesh.positions[3 * v + 2]};
      bool on_boundary = false;
      for (const Ring* ring : {&p.outer}) {
        for (std::size_t i = 0; i < ring->size(); ++i)
          on_boundary = on_boundary || geo2::point_segment_distance2(q, (*ring)[i], (*ring)[(i + 1) % ring->size()]) < 1e-8;
      }
      for (const auto& h : p.holes)
        for (std::size_t i = 0; i < h.size(); ++i)
          on_boundary = on_boundary || geo2::point_segment_distance2(q, h[i], h[(i + 1) % h.size()]) < 1e-8;
      bool inner = geo2::inside(p.outer, q);
      for (const auto& h : p.holes) inner = inner && !geo2::inside(h, q);
      in = in || inner || on_boundary;
    }
    EXPECT_TRUE(in) << "vertex " << v << " outside the footprint";
  }
  EXPECT_EQ(r.closed.edges_not_twice, 0u);
  EXPECT_EQ(r.closed.edges_same_direction, 0u);
  EXPECT_GT(r.closed.volume, 0);
  EXPECT_LE(r.max_y, scaled_top(b, opt) + 1e-4);
  return r;
}

}  // namespace

TEST(Roofs, FlatIsThePrism) {
  const Building b = house({rect(10, 6)}, "flat");
  const Built r = build(b);
  EXPECT_EQ(r.outcome.method, "flat");
  EXPECT_NEAR(r.closed.volume, 60 * 10, 1e-3);
  EXPECT_EQ(r.roof_normals.size(), 1u);
}

TEST(Roofs, GabledRectangleHasTwoPlanesAndGableWalls) {
  const Building b = house({rect(12, 6)}, "gabled");
  const Built r = build(b);
  EXPECT_EQ(r.outcome.method, "gable");
  EXPECT_EQ(r.roof_normals.size(), 2u);
  EXPECT_NEAR(r.max_y, 10, 1e-4);
  EXPECT_NEAR(r.max_wall_y, 10, 1e-4);  // the gable walls reach the ridge
  // prism up to the eaves + a triangular prism of the roof
  EXPECT_NEAR(r.closed.volume, 72 * 6 + 0.5 * 6 * 4 * 12, 1e-2);
}

TEST(Roofs, GabledAcrossTurnsTheRidge) {
  Building b = house({rect(12, 6)}, "gabled");
  b.roof.orientation = "across";
  const Built r = build(b);
  EXPECT_NEAR(r.closed.volume, 72 * 6 + 0.5 * 12 * 4 * 6, 1e-2);
}

TEST(Roofs, HippedRectangleHasFourPlanes) {
  const Building b = house({rect(12, 6)}, "hipped");
  const Built r = build(b);
  EXPECT_EQ(r.outcome.method, "skeleton");
  EXPECT_EQ(r.roof_normals.size(), 4u);
  EXPECT_NEAR(r.max_y, 10, 1e-4);
  EXPECT_NEAR(r.max_wall_y, 6, 1e-4);  // walls stop at the eaves
  // hipped volume lies between the eaves prism and the gabled one
  EXPECT_GT(r.closed.volume, 72 * 6 + 1);
  EXPECT_LT(r.closed.volume, 72 * 6 + 0.5 * 6 * 4 * 12 - 1);
}

TEST(Roofs, GabledConcaveUsesTheSkeletonWithGableEnds) {
  const Building b = house({ell()}, "gabled");
  const Built r = build(b);
  EXPECT_EQ(r.outcome.method, "skeleton");
  EXPECT_NEAR(r.max_wall_y, 10, 1e-3);  // the two ends became gable walls
}

TEST(Roofs, HalfHippedHasSmallHipsOnGableWalls) {
  const Building b = house({rect(12, 6)}, "half-hipped");
  const Built r = build(b);
  EXPECT_EQ(r.roof_normals.size(), 4u);
  EXPECT_NEAR(r.max_wall_y, 8, 1e-3);  // eaves 6 + half of the 4 m roof
  EXPECT_NEAR(r.max_y, 10, 1e-4);
}

TEST(Roofs, PyramidalHasOneApex) {
  const Building b = house({rect(8, 8)}, "pyramidal");
  const Built r = build(b);
  EXPECT_EQ(r.outcome.method, "pyramid");
  EXPECT_EQ(r.roof_normals.size(), 4u);
  EXPECT_NEAR(r.closed.volume, 64 * 6 + 64 * 4 / 3.0, 1e-2);
}

TEST(Roofs, SkillionFallsTowardsRoofDirection) {
  Building b = house({rect(10, 6)}, "skillion");
  b.roof.direction = 180;  // facing south: high at the north wall
  const Built r = build(b);
  EXPECT_EQ(r.roof_normals.size(), 1u);
  const std::array<int, 3> n = *r.roof_normals.begin();
  EXPECT_GT(n[2], 0);  // glTF +z is south
  EXPECT_NEAR(r.closed.volume, 60 * 6 + 0.5 * 60 * 4, 1e-2);
}

TEST(Roofs, CourtyardRoofsAreClosed) {
  for (const char* shape : {"hipped", "gabled", "half-hipped", "skillion", "pyramidal", "flat"}) {
    SCOPED_TRACE(shape);
    const Built r = build(house({courtyard()}, shape));
    EXPECT_GT(r.closed.volume, 800 * 6);
  }
}

TEST(Roofs, MultiPolygonAndAngle) {
  Building b = house({rect(10, 6), rect(8, 8, 20, 0)}, "hipped", 12, 0);
  b.roof.angle = 45;
  const Built r = build(b);
  EXPECT_NEAR(r.max_y, 12, 1e-4);
  // 45° over the 6 m deep house: 3 m of roof; over the 8 m square: 4 m
  EXPECT_NEAR(r.max_wall_y, 12 - 3, 1e-3);
}

TEST(Roofs, PanoramicScaling) {
  RoofOptions opt;
  opt.body_height_scale = 2;
  opt.roof_height_scale = 0.5;
  const Built r = build(house({rect(12, 6)}, "hipped", 10, 4), opt);
  EXPECT_NEAR(r.max_wall_y, 12, 1e-3);  // eaves 6 × 2
  EXPECT_NEAR(r.max_y, 14, 1e-3);       // + roof 4 × 0.5
}

TEST(Roofs, PlausibleDefault) {
  RoofOptions opt;
  opt.default_shape = "plausible";
  Building b = house({rect(12, 6)}, "");
  b.building = "house";
  const Built r = build(b, opt);
  EXPECT_EQ(r.outcome.method, "gable");
  EXPECT_EQ(r.outcome.fallbacks, std::vector<std::string>{"roof_shape_default"});
  Building office = house({rect(40, 30)}, "");
  office.building = "office";
  EXPECT_EQ(build(office, opt).outcome.method, "flat");
}

TEST(Roofs, RidgesHipsAndEavesAreEdges) {
  const Building b = house({rect(12, 6)}, "hipped", 10, 1.0);  // a 1 m roof: ~10° pitch, under the 30° crease angle
  const Built r = build(b);
  EdgeSet e;
  derive_edges(r.mesh, 0, {}, e);
  // 4 ground + 4 corners + 4 eaves + 4 hips + 1 ridge
  EXPECT_EQ(e.lines.size() / 2, 17u);
  EXPECT_EQ(test::outline_pairs_not_triangle_edges(r.mesh.indices, e.lines), 0u);
}

TEST(Skeleton, FacesFollowTheirEdges) {
  Polygon p = ell();
  Skeleton sk;
  std::string why;
  ASSERT_EQ(compute_skeleton(p, sk, why), SkeletonStatus::ok) << why;
  EXPECT_EQ(sk.faces.size(), 6u);
  EXPECT_TRUE(roofs::skeleton_verify(p, sk, why)) << why;
  // a clockwise outer ring is refused by CGAL or by the verification
  Polygon cw = p;
  std::reverse(cw.outer.begin(), cw.outer.end());
  Skeleton bad;
  EXPECT_FALSE(compute_skeleton(cw, bad, why) == SkeletonStatus::ok && roofs::skeleton_verify(cw, bad, why));
}
