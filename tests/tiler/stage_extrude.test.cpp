// triangulate_polygon + extrude_lod1: closed, watertight, consistently
// oriented, positive volume equal to area × height, surfaces tagged.
#include <gtest/gtest.h>

#include <cmath>

#include "../../tiler/src/model/geometry2d.h"
#include "merian/pipeline.h"
#include "test_meshes.h"

using namespace merian;

namespace {

Building prism(std::vector<Polygon> fp, double h, double min_h = 0) {
  Building b;
  b.footprint = std::move(fp);
  b.height = h;
  b.min_height = min_h;
  return b;
}

double area(const std::vector<Polygon>& fp) {
  double a = 0;
  for (const auto& p : fp) {
    a += geo2::signed_area(p.outer);
    for (const auto& h : p.holes) a += geo2::signed_area(h);
  }
  return a;
}

void expect_closed(const Building& b) {
  Mesh m;
  std::vector<uint32_t> scratch;
  ASSERT_TRUE(extrude_lod1(b, {3, 4, 0}, 7, m, scratch));
  const auto c = test::check_closed(m.positions, m.feature_ids, m.indices);
  EXPECT_GT(c.triangles, 0u);
  EXPECT_EQ(c.edges_not_twice, 0u);
  EXPECT_EQ(c.edges_same_direction, 0u);
  EXPECT_NEAR(c.volume, area(b.footprint) * (b.height - b.min_height), 1e-3 * c.volume);
  for (uint32_t f : m.feature_ids) EXPECT_EQ(f, 7u);
  // flat normals are unit length and point away from the triangle's side
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const float* a = &m.positions[3 * m.indices[t]];
    const float* bb = &m.positions[3 * m.indices[t + 1]];
    const float* cc = &m.positions[3 * m.indices[t + 2]];
    const float u[3] = {bb[0] - a[0], bb[1] - a[1], bb[2] - a[2]}, v[3] = {cc[0] - a[0], cc[1] - a[1], cc[2] - a[2]};
    const float n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const float* vn = &m.normals[3 * m.indices[t]];
    EXPECT_GT(n[0] * vn[0] + n[1] * vn[1] + n[2] * vn[2], 0) << "triangle " << t / 3;
  }
  // surface tags (docs/tile-format.md): top cap roof (faces up), bottom cap ground
  // (faces down), sides wall (vertical), one tag per triangle
  ASSERT_EQ(m.surfaces.size(), m.vertex_count());
  std::size_t count[3] = {0, 0, 0};
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const uint8_t s = m.surfaces[m.indices[t]];
    ASSERT_LE(s, 2u);
    ++count[s];
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = m.indices[t + k];
      EXPECT_EQ(m.surfaces[v], s) << "triangle " << t / 3;
      const float ny = m.normals[3 * v + 1];
      EXPECT_EQ(ny, s == 2 ? 1.0f : s == 0 ? -1.0f : 0.0f) << "triangle " << t / 3 << " surface " << int(s);
    }
  }
  EXPECT_EQ(count[0], count[2]);  // the caps share one triangulation
  EXPECT_GT(count[1], 0u);
}

}  // namespace

TEST(Triangulate, SquareWithHoleHasEulerTriangleCount) {
  Polygon p{{{0, 0}, {10, 0}, {10, 10}, {0, 10}}, {{{3, 3}, {3, 6}, {6, 6}, {6, 3}}}};
  std::vector<uint32_t> tris;
  ASSERT_TRUE(triangulate_polygon(p, tris));
  // a polygon with n vertices and h holes has n + 2h - 2 triangles
  EXPECT_EQ(tris.size() / 3, 8u + 2u - 2u);
  for (uint32_t i : tris) EXPECT_LT(i, 8u);
}

TEST(Triangulate, CrossingRingsAreReported) {
  Polygon p{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}, {}};
  std::vector<uint32_t> tris;
  EXPECT_FALSE(triangulate_polygon(p, tris));
}

TEST(Extrude, BoxIsClosed) { expect_closed(prism({{{{0, 0}, {10, 0}, {10, 8}, {0, 8}}, {}}}, 12)); }

TEST(Extrude, ConcaveLShapeIsClosed) {
  expect_closed(prism({{{{0, 0}, {20, 0}, {20, 5}, {5, 5}, {5, 20}, {0, 20}}, {}}}, 7, 2));
}

TEST(Extrude, CourtyardIsClosed) {
  expect_closed(prism({{{{0, 0}, {30, 0}, {30, 30}, {0, 30}}, {{{10, 10}, {10, 20}, {20, 20}, {20, 10}}}}}, 20));
}

TEST(Extrude, MultiPolygonIsClosed) {
  expect_closed(prism({{{{0, 0}, {5, 0}, {5, 5}, {0, 5}}, {}}, {{{10, 0}, {15, 0}, {12, 6}}, {}}}, 4));
}

TEST(Extrude, ManySidedIsClosed) {
  Ring r;
  for (int i = 0; i < 64; ++i) r.push_back({20 * std::cos(i * M_PI / 32), 20 * std::sin(i * M_PI / 32)});
  expect_closed(prism({{r, {}}}, 30));
}

TEST(Extrude, FailureLeavesTheMeshUntouched) {
  Mesh m;
  std::vector<uint32_t> scratch;
  ASSERT_TRUE(extrude_lod1(prism({{{{0, 0}, {1, 0}, {1, 1}}, {}}}, 3), {}, 0, m, scratch));
  const std::size_t nv = m.vertex_count(), ni = m.indices.size();
  EXPECT_FALSE(extrude_lod1(prism({{{{0, 0}, {10, 10}, {10, 0}, {0, 10}}, {}}}, 3), {}, 1, m, scratch));
  EXPECT_EQ(m.vertex_count(), nv);
  EXPECT_EQ(m.indices.size(), ni);
}

TEST(Edges, BoxHasTwelveCreases) {
  Mesh m;
  std::vector<uint32_t> scratch;
  ASSERT_TRUE(extrude_lod1(prism({{{{0, 0}, {10, 0}, {10, 8}, {0, 8}}, {}}}, 12), {}, 0, m, scratch));
  EdgeSet e;
  derive_edges(m, 0, {}, e);
  EXPECT_EQ(e.lines.size() / 2, 12u);
  EXPECT_EQ(test::outline_pairs_not_triangle_edges(m.indices, e.lines), 0u);
  for (auto c : e.classes) EXPECT_EQ(c, EdgeClass::crease);
}

TEST(Edges, NearlyStraightWallSeamIsNotDrawn) {
  // a vertex where the wall turns by ~3°: below the 30° crease threshold
  Mesh m;
  std::vector<uint32_t> scratch;
  ASSERT_TRUE(extrude_lod1(prism({{{{0, 0}, {10, -0.5}, {20, 0}, {20, 10}, {0, 10}}, {}}}, 5), {}, 0, m, scratch));
  EdgeSet e;
  derive_edges(m, 0, {}, e);
  // 5 top + 5 bottom cap edges, 4 vertical corners (not the seam)
  EXPECT_EQ(e.lines.size() / 2, 14u);
  EdgeSet all;
  derive_edges(m, 0, EdgeOptions{1.0}, all);
  EXPECT_EQ(all.lines.size() / 2, 15u);
}

TEST(Edges, OpenMeshHasBorders) {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  m.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
  m.feature_ids = {0, 0, 0};
  m.indices = {0, 1, 2};
  EdgeSet e;
  derive_edges(m, 0, {}, e);
  EXPECT_EQ(e.lines.size() / 2, 3u);
  for (auto c : e.classes) EXPECT_EQ(c, EdgeClass::border);
}

TEST(Edges, OnlyTheGivenRangeIsLookedAt) {
  Mesh m;
  std::vector<uint32_t> scratch;
  ASSERT_TRUE(extrude_lod1(prism({{{{0, 0}, {10, 0}, {10, 8}, {0, 8}}, {}}}, 12), {}, 0, m, scratch));
  const std::size_t first = m.indices.size();
  ASSERT_TRUE(extrude_lod1(prism({{{{20, 0}, {30, 0}, {25, 8}}, {}}}, 12), {}, 1, m, scratch));
  EdgeSet e;
  derive_edges(m, first, {}, e);
  EXPECT_EQ(e.lines.size() / 2, 9u);
  for (uint32_t v : e.lines) EXPECT_EQ(m.feature_ids[v], 1u);
}
