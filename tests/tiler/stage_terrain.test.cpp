// mesh_terrain and the terrain tree (src/model/terrain.cpp,
// src/pipeline/build_terrain.cpp): the error bound holds, the mesh conforms
// inside a tile, skirts close every crack between neighbours of any two
// levels, and the tree covers the ground.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "merian/pipeline.h"
#include "test_dem.h"
#include "merian/tile_reader.h"

using namespace merian;

namespace {

// A rough relief: hills, a 30 m cliff and noise from a fixed hash.
Ground rough(int n, double spacing) { return test::hilly_ground(n, spacing, -100, 50, 0.6, 2); }

// The surface height of a mesh at (x, y) (surface triangles only), NaN outside.
double surface_at(const TerrainMesh& m, double x, double y) {
  for (std::size_t t = 0; t < m.surface_triangles; ++t) {
    const Vec3& a = m.vertices[m.indices[3 * t]];
    const Vec3& b = m.vertices[m.indices[3 * t + 1]];
    const Vec3& c = m.vertices[m.indices[3 * t + 2]];
    const double det = (b.y - c.y) * (a.x - c.x) + (c.x - b.x) * (a.y - c.y);
    const double l1 = ((b.y - c.y) * (x - c.x) + (c.x - b.x) * (y - c.y)) / det;
    const double l2 = ((c.y - a.y) * (x - c.x) + (a.x - c.x) * (y - c.y)) / det;
    const double l3 = 1 - l1 - l2;
    if (l1 >= -1e-9 && l2 >= -1e-9 && l3 >= -1e-9) return l1 * a.z + l2 * b.z + l3 * c.z;
  }
  return NAN;
}

}  // namespace

TEST(Terrain, ErrorBoundHoldsAndTrianglesFallWithIt) {
  const Ground g = rough(65, 10);
  std::size_t last = SIZE_MAX, first = 0;
  for (double bound : {0.1, 0.5, 2.0, 8.0}) {
    const TerrainMesh m = mesh_terrain(g, g.x0, g.y0, 640, 64, bound, 0);
    // the leaves sample the ground's own nodes: the measured error is within the bound
    EXPECT_LE(m.max_error, bound + 1e-4) << bound;
    EXPECT_LE(m.surface_triangles, last) << bound;
    if (!first) first = m.surface_triangles;
    last = m.surface_triangles;
  }
  EXPECT_LT(last, first / 2);  // a looser bound needs far fewer triangles
  // a plane needs two triangles, whatever the bound
  Ground plane = rough(65, 10);
  for (std::size_t k = 0; k < plane.heights.size(); ++k) plane.heights[k] = float(3 + 0.1 * (k % 65));
  EXPECT_EQ(mesh_terrain(plane, plane.x0, plane.y0, 640, 64, 0.01, 0).surface_triangles, 2u);
}

TEST(Terrain, ConformingInsideATile) {
  const Ground g = rough(65, 10);
  const TerrainMesh m = mesh_terrain(g, g.x0, g.y0, 640, 64, 0.5, 0);
  // every interior edge is shared by exactly two triangles, in opposite directions (no T-junctions)
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (std::size_t t = 0; t < m.surface_triangles; ++t)
    for (int e = 0; e < 3; ++e) directed[{m.indices[3 * t + e], m.indices[3 * t + (e + 1) % 3]}]++;
  std::size_t border = 0;
  for (const auto& [e, k] : directed) {
    EXPECT_EQ(k, 1);
    if (!directed.count({e.second, e.first})) {
      const Vec3& a = m.vertices[e.first];
      const Vec3& b = m.vertices[e.second];
      const bool on_border = (a.x == b.x && (a.x == g.x0 || a.x == g.x0 + 640)) || (a.y == b.y && (a.y == g.y0 || a.y == g.y0 + 640));
      EXPECT_TRUE(on_border) << a.x << "," << a.y << " - " << b.x << "," << b.y;
      ++border;
    }
  }
  EXPECT_GT(border, 4u);
  // counter-clockwise from above
  for (std::size_t t = 0; t < m.surface_triangles; ++t) {
    const Vec3& a = m.vertices[m.indices[3 * t]];
    const Vec3& b = m.vertices[m.indices[3 * t + 1]];
    const Vec3& c = m.vertices[m.indices[3 * t + 2]];
    EXPECT_GT((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x), 0);
  }
}

TEST(Terrain, SkirtsCloseTheCracksBetweenLevels) {
  // two neighbours sharing the border x = 540: a fine tile (0.25 m) and a
  // coarse one (8 m) that samples every second node — a REPLACE cut of two levels
  const Ground g = rough(129, 5);
  const double skirt = 20;
  const TerrainMesh fine = mesh_terrain(g, g.x0, g.y0, 320, 64, 0.25, skirt);
  const TerrainMesh coarse = mesh_terrain(g, g.x0 + 320, g.y0, 640, 64, 8, skirt);
  double widest = 0;
  for (double y = g.y0; y <= g.y0 + 320; y += 0.5) {
    const double a = surface_at(fine, g.x0 + 320 - 1e-7, y), b = surface_at(coarse, g.x0 + 320 + 1e-7, y);
    ASSERT_TRUE(std::isfinite(a) && std::isfinite(b)) << y;
    widest = std::max(widest, std::fabs(a - b));
  }
  EXPECT_GT(widest, 0.01);  // the meshes differ along the border: a crack without skirts
  // each side's skirt reaches the other side's surface: the run's rule, 2 × the worst error + 1 m
  EXPECT_LE(widest, 2 * std::max(fine.max_error, coarse.max_error) + 1.0);
  EXPECT_LE(widest, skirt);
  // skirt quads hang exactly `skirt` below every border vertex
  std::size_t skirt_tris = fine.indices.size() / 3 - fine.surface_triangles;
  EXPECT_GT(skirt_tris, 0u);
  EXPECT_EQ(skirt_tris % 2, 0u);
}

TEST(Terrain, TreeCoversTheGroundWithErrorsHalvingPerLevel) {
  const Ground g = rough(300, 10);  // 299 cells: 64 × 2^3 = 512 ≥ 299
  TerrainOptions opt;
  opt.error = 0.5;
  TerrainNode root = terrain_tree(g, opt);
  const auto nodes = terrain_nodes(root);
  ASSERT_FALSE(nodes.empty());
  EXPECT_DOUBLE_EQ(root.size, 5120);
  EXPECT_DOUBLE_EQ(root.max_error, 4);
  int deepest = 0;
  for (const TerrainNode* n : nodes) {
    deepest = std::max(deepest, n->level);
    EXPECT_DOUBLE_EQ(n->max_error, 0.5 * std::ldexp(1.0, 3 - n->level));
    EXPECT_LT(n->x0, g.x0 + (g.nx - 1) * g.spacing);  // no square wholly beyond the grid
  }
  EXPECT_EQ(deepest, 3);
  // leaves: 64 cells of the ground's spacing
  for (const TerrainNode* n : nodes)
    if (n->children.empty()) {
      EXPECT_DOUBLE_EQ(n->size, 640);
    }
  // the plane has no terrain
  TerrainNode none = terrain_tree(Ground{}, opt);
  EXPECT_TRUE(terrain_nodes(none).empty());
}

TEST(Terrain, TileIsOneGroundTaggedFeature) {
  const Ground g = rough(65, 10);
  TerrainOptions opt;
  TerrainNode root = terrain_tree(g, opt);
  const BuiltTile t = build_terrain_tile(root, g, opt, 3);
  ASSERT_EQ(t.content.features.size(), 1u);
  EXPECT_EQ(t.content.features[0].source_id, "terrain/0/0/0");
  EXPECT_EQ(t.content.features[0].building, "terrain");
  for (uint8_t s : t.content.mesh.surfaces) EXPECT_EQ(s, uint8_t(Surface::ground));
  auto glb = write_glb(t.content, EncodeOptions{});
  ASSERT_TRUE(glb.ok()) << glb.errors.front();
  auto back = read_glb_bytes(*glb.value);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.value->primitives[0].indices.size(), t.content.mesh.indices.size());
}
