// Ground features draped on the terrain (src/model/terrain_surface.cpp,
// src/pipeline/build_ground_tile.cpp): every draped vertex lies `lift` above
// the surface the terrain leaves draw under it (each leaf meshed again here and
// searched triangle by triangle, not through TerrainSurface), no triangle dips
// under it, the area is the flat one's and the outlines stay the only edges;
// on a rough synthetic relief across leaf borders and on Monaco's SRTM3 DEM
// with its OSM streets, water, green and the sea cut into the ground.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "merian/pipeline.h"
#include "test_dem.h"
#include "merian/tiler.h"


using namespace merian;
namespace fs = std::filesystem;

namespace {

// Hills, a 30 m cliff and a fixed-hash noise: many RTIN triangles, steep ones.
Ground relief(int n, double spacing) { return test::hilly_ground(n, spacing, -300, -250, 0.55, 3); }

struct LeafMesh {
  double x0, y0, size;
  TerrainMesh mesh;
};

// The leaves as the terrain tiles mesh them.
std::vector<LeafMesh> leaf_meshes(const Ground& g, const TerrainOptions& opt) {
  TerrainNode root = terrain_tree(g, opt);
  std::vector<LeafMesh> out;
  for (TerrainNode* n : terrain_nodes(root))
    if (n->children.empty()) out.push_back({n->x0, n->y0, n->size, mesh_terrain(g, n->x0, n->y0, n->size, opt.cells, n->max_error, 0)});
  return out;
}

// Heights of every leaf surface over (x, y) (more than one on a border between leaves).
std::vector<double> leaf_heights(const std::vector<LeafMesh>& leaves, double x, double y) {
  std::vector<double> out;
  const double eps = 1e-6;
  for (const auto& l : leaves) {
    if (x < l.x0 - eps || x > l.x0 + l.size + eps || y < l.y0 - eps || y > l.y0 + l.size + eps) continue;
    const TerrainMesh& m = l.mesh;
    for (std::size_t t = 0; t < m.surface_triangles; ++t) {
      const Vec3& a = m.vertices[m.indices[3 * t]];
      const Vec3& b = m.vertices[m.indices[3 * t + 1]];
      const Vec3& c = m.vertices[m.indices[3 * t + 2]];
      if (x < std::min({a.x, b.x, c.x}) - eps || x > std::max({a.x, b.x, c.x}) + eps || y < std::min({a.y, b.y, c.y}) - eps ||
          y > std::max({a.y, b.y, c.y}) + eps)
        continue;
      const double det = (b.y - c.y) * (a.x - c.x) + (c.x - b.x) * (a.y - c.y);
      const double l1 = ((b.y - c.y) * (x - c.x) + (c.x - b.x) * (y - c.y)) / det;
      const double l2 = ((c.y - a.y) * (x - c.x) + (a.x - c.x) * (y - c.y)) / det;
      const double l3 = 1 - l1 - l2;
      if (l1 >= -1e-7 && l2 >= -1e-7 && l3 >= -1e-7) {
        out.push_back(l1 * a.z + l2 * b.z + l3 * c.z);
        break;
      }
    }
  }
  return out;
}

struct DrapeCheck {
  std::size_t vertices = 0, off = 0, triangles = 0, under = 0, outside = 0;
  double worst_vertex = 0, worst_under = 0;
};

// A built ground tile against the leaves: each vertex `lift` above the highest
// leaf under it (and on one of them); each triangle's centroid not under any
// leaf surface holding it.
void check(const BuiltTile& t, const std::vector<LeafMesh>& leaves, double lift, DrapeCheck& r) {
  const auto& p = t.content.mesh.positions;
  auto at = [&](uint32_t v) { return Vec3{p[3 * v] + t.centre.x, -p[3 * v + 2] + t.centre.y, p[3 * v + 1] + t.centre.z}; };
  const double eps = 2e-3;  // float positions in a 500 m tile: ~30 µm; heights ~100 m: ~8 µm
  for (uint32_t v = 0; v < t.content.mesh.vertex_count(); ++v) {
    const Vec3 q = at(v);
    const auto hs = leaf_heights(leaves, q.x, q.y);
    if (hs.empty()) {
      ++r.outside;
      continue;
    }
    ++r.vertices;
    double best = 1e300, top = -1e300;
    for (double h : hs) best = std::min(best, std::fabs(q.z - lift - h)), top = std::max(top, h);
    r.worst_vertex = std::max(r.worst_vertex, best);
    if (best > eps || q.z - lift < top - eps) ++r.off;
  }
  const auto& ix = t.content.mesh.indices;
  for (std::size_t k = 0; k + 2 < ix.size(); k += 3) {
    const Vec3 a = at(ix[k]), b = at(ix[k + 1]), c = at(ix[k + 2]);
    const Vec3 m{(a.x + b.x + c.x) / 3, (a.y + b.y + c.y) / 3, (a.z + b.z + c.z) / 3};
    const auto hs = leaf_heights(leaves, m.x, m.y);
    if (hs.empty()) continue;
    ++r.triangles;
    for (double h : hs) {
      r.worst_under = std::max(r.worst_under, h + lift - m.z);
      if (m.z < h + lift - eps) ++r.under;
    }
  }
}

// Edges of a built tile whose midpoint lies on no feature's ring (1 mm): the
// outlines are the only edges, the cuts along the terrain draw none.
std::size_t edges_off_outlines(const BuiltTile& t, const std::vector<GroundFeature>& fs) {
  const double cell = 8;
  std::map<std::pair<long, long>, std::vector<std::array<Vec2, 2>>> grid;
  for (const auto& f : fs)
    for (const auto& poly : f.area) {
      std::vector<const Ring*> rings{&poly.outer};
      for (const auto& h : poly.holes) rings.push_back(&h);
      for (const Ring* rg : rings)
        for (std::size_t i = 0; i < rg->size(); ++i) {
          const Vec2 u = (*rg)[i], w = (*rg)[(i + 1) % rg->size()];
          for (long y = long(std::floor(std::min(u.y, w.y) / cell)); y <= long(std::floor(std::max(u.y, w.y) / cell)); ++y)
            for (long x = long(std::floor(std::min(u.x, w.x) / cell)); x <= long(std::floor(std::max(u.x, w.x) / cell)); ++x)
              grid[{x, y}].push_back({u, w});
        }
    }
  std::size_t off = 0;
  const auto& p = t.content.mesh.positions;
  for (std::size_t e = 0; e + 1 < t.content.edges.lines.size(); e += 2) {
    const uint32_t a = t.content.edges.lines[e], b = t.content.edges.lines[e + 1];
    const double mx = (p[3 * a] + p[3 * b]) / 2 + t.centre.x, my = -(p[3 * a + 2] + p[3 * b + 2]) / 2 + t.centre.y;
    double d = 1e300;
    if (auto it = grid.find({long(std::floor(mx / cell)), long(std::floor(my / cell))}); it != grid.end())
      for (const auto& [u, w] : it->second) {
        const double dx = w.x - u.x, dy = w.y - u.y, l2 = dx * dx + dy * dy;
        const double s = l2 > 0 ? std::clamp(((mx - u.x) * dx + (my - u.y) * dy) / l2, 0.0, 1.0) : 0.0;
        d = std::min(d, std::hypot(mx - u.x - s * dx, my - u.y - s * dy));
      }
    if (d > 1e-3) ++off;
  }
  return off;
}

double plan_area(const BuiltTile& t) {
  const auto& p = t.content.mesh.positions;
  const auto& ix = t.content.mesh.indices;
  double a = 0;
  for (std::size_t k = 0; k + 2 < ix.size(); k += 3) {
    const uint32_t i = ix[k], j = ix[k + 1], l = ix[k + 2];
    const double ax = p[3 * j] - p[3 * i], az = -(p[3 * j + 2] - p[3 * i + 2]);
    const double bx = p[3 * l] - p[3 * i], bz = -(p[3 * l + 2] - p[3 * i + 2]);
    a += 0.5 * (ax * bz - az * bx);
  }
  return a;
}

GroundFeature feature(std::string id, Surface cls, Polygon poly) {
  GroundFeature f{std::move(id), cls, {std::move(poly)}, {}};
  for (const auto& v : f.area[0].outer) f.bounds.add(Vec3{v.x, v.y, 0});
  return f;
}

}  // namespace

TEST(GroundDrape, EveryVertexLiesLiftAboveTheLeafSurface) {
  const Ground g = relief(97, 10);  // 960 m: leaves of 16 cells, 6 × 6 of them
  TilerOptions opt;
  opt.terrain.cells = 16;
  const std::vector<LeafMesh> leaves = leaf_meshes(g, opt.terrain);
  ASSERT_GT(leaves.size(), 4u);
  const TerrainNode root = terrain_tree(g, opt.terrain);
  const TerrainSurface drape = terrain_surface(g, root, opt.terrain);
  ASSERT_EQ(drape.leaves.size(), leaves.size());
  // a street across two leaf borders and the cliff, a park with a pond (a hole)
  // over a leaf corner, a diagonal strip
  std::vector<GroundFeature> fs;
  fs.push_back(feature("way/1", Surface::street, {{{-250, -6}, {400, -6}, {400, 6}, {-250, 6}}, {}}));
  fs.push_back(feature("way/2", Surface::green,
                       {{{-120, -130}, {60, -140}, {70, 50}, {-110, 60}}, {{{-40, -40}, {-40, 10}, {20, 10}, {20, -40}}}}));
  fs.push_back(feature("way/3", Surface::water, {{{-280, -230}, {-260, -240}, {300, 320}, {280, 330}}, {}}));
  GroundTile tile{0, 0, -300, -250, 1000, {0, 1, 2}};
  const BuiltTile draped = build_ground_tile(tile, fs, default_ground_rules(), opt, &drape);
  const BuiltTile flat = build_ground_tile(tile, fs, default_ground_rules(), opt);
  ASSERT_EQ(draped.content.features.size(), 3u);
  DrapeCheck r;
  check(draped, leaves, opt.ground.lift, r);
  EXPECT_EQ(r.outside, 0u);
  EXPECT_GT(r.vertices, flat.content.mesh.vertex_count());  // cut along the leaves' triangles
  EXPECT_EQ(r.off, 0u) << "worst vertex " << r.worst_vertex << " m off lift above the leaf surface";
  EXPECT_EQ(r.under, 0u) << "worst " << r.worst_under << " m under lift above a leaf";
  // the plan is the flat one's: nothing lost, nothing drawn twice
  EXPECT_NEAR(plan_area(draped), plan_area(flat), 1e-3 * plan_area(flat));
  // edges: the outlines only, never a terrain seam
  EXPECT_EQ(edges_off_outlines(draped, fs), 0u);
  EXPECT_GT(draped.content.edges.lines.size(), 0u);
  RecordProperty("draped_vertices", int(r.vertices));
  RecordProperty("worst_vertex_um", int(std::round(r.worst_vertex * 1e6)));
}

TEST(GroundDrape, WithoutTerrainTheTileIsTheFlatOne) {
  const Ground plane;
  TilerOptions opt;
  const TerrainSurface none = terrain_surface(plane, terrain_tree(plane, opt.terrain), opt.terrain);
  EXPECT_TRUE(none.empty());
  std::vector<GroundFeature> fs{feature("way/1", Surface::street, {{{0, 0}, {50, 0}, {50, 8}, {0, 8}}, {}})};
  GroundTile tile{0, 0, -100, -100, 500, {0}};
  const BuiltTile a = build_ground_tile(tile, fs, default_ground_rules(), opt, &none);
  const BuiltTile b = build_ground_tile(tile, fs, default_ground_rules(), opt);
  EXPECT_EQ(a.content.mesh.positions, b.content.mesh.positions);
  EXPECT_EQ(a.content.mesh.indices, b.content.mesh.indices);
  for (std::size_t v = 0; v < a.content.mesh.vertex_count(); ++v) EXPECT_FLOAT_EQ(a.content.mesh.positions[3 * v + 1], opt.ground.lift);
}

TEST(GroundDrape, MonacoStreetsWaterAndGreenFollowTheLeaves) {
  const std::string dem = test::shared_data("dem/monaco_srtm3.tif");
  if (!fs::exists(dem)) GTEST_SKIP() << dem << " is absent (../shared/data): Monaco's draped ground is not tested";
  TilerOptions opt;
  opt.inputs = {MERIAN_TEST_DATA "/../../data/osm/monaco.osm.gz"};
  opt.dem.files = {dem};
  auto prep = prepare(opt);
  ASSERT_TRUE(prep.ok()) << (prep.errors.empty() ? "" : prep.errors.front());
  Prepared& P = *prep.value;
  ASSERT_FALSE(P.ground.flat());
  // the coastline's sea cut the SRTM3 ground: its blurred coast (up to 24 m over the water) is at 0
  EXPECT_GT(P.sea_nodes_lowered, 50);
  RecordProperty("sea_nodes_lowered", int(P.sea_nodes_lowered));
  // the ground stage's own steps (run.cpp build_ground)
  Box extent = P.extent;
  for (const auto& l : P.ground_lines)
    for (const auto& v : l.points) extent.add(Vec3{v.x, v.y, 0});
  GroundStats stats;
  std::vector<Incomplete> incomplete;
  const auto features = make_ground_features(P.ground_lines, P.source.areas, P.frame, extent, default_ground_rules(), opt.ground,
                                             stats, incomplete);
  ASSERT_GT(features.size(), 100u);
  for (const auto& f : features) extent.add(f.bounds);
  const auto grid = ground_grid(features, extent, opt.ground.tile_size);
  const TerrainNode root = terrain_tree(P.ground, opt.terrain);
  const TerrainSurface drape = terrain_surface(P.ground, root, opt.terrain);
  const std::vector<LeafMesh> leaves = leaf_meshes(P.ground, opt.terrain);
  DrapeCheck r;
  std::size_t edges = 0, edges_off = 0;
  double lo = 1e300, hi = -1e300;
  for (const auto& t : grid) {
    const BuiltTile b = build_ground_tile(t, features, default_ground_rules(), opt, &drape);
    check(b, leaves, opt.ground.lift, r);
    std::vector<GroundFeature> own;
    for (uint32_t i : t.features) own.push_back(features[i]);
    edges_off += edges_off_outlines(b, own);
    edges += b.content.edges.lines.size() / 2;
    lo = std::min(lo, b.bounds.lo.z), hi = std::max(hi, b.bounds.hi.z);
  }
  EXPECT_GT(r.vertices, 10000u);
  EXPECT_GT(hi - lo, 50);
  EXPECT_GT(edges, 10000u);
  EXPECT_EQ(edges_off, 0u) << "of " << edges << " edges";  // Monaco is steep: the features climb with the terrain
  EXPECT_EQ(r.off, 0u) << "worst vertex " << r.worst_vertex << " m off lift above the leaf surface";
  EXPECT_EQ(r.under, 0u) << "worst " << r.worst_under << " m under lift above a leaf";
  RecordProperty("draped_vertices", int(r.vertices));
  RecordProperty("vertices_beyond_the_leaves", int(r.outside));
  RecordProperty("height_span_m", int(std::round(hi - lo)));
}
