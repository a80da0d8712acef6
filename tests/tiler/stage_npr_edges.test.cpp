// MERIAN_npr_edges (docs/tile-format.md): after Draco, every decoded edge is an
// edge of a decoded triangle, its two normals are the normals of the two
// triangles at that edge, classes come from the geometry (box, pyramid roof,
// round tower), smooth seams are silhouette-only, seeds are stable.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "merian/pipeline.h"
#include "merian/tile_reader.h"
#include "test_meshes.h"

using namespace merian;

namespace {

// Encodes and decodes `c`: the reader derives the edge records.
DecodedPrimitive decode(const TileContent& c) {
  auto glb = write_glb(c, {});
  EXPECT_TRUE(glb.ok()) << (glb.errors.empty() ? "" : glb.errors.front());
  auto t = read_glb_bytes(*glb.value);
  EXPECT_TRUE(t.ok()) << (t.errors.empty() ? "" : t.errors.front());
  EXPECT_EQ(t.value->primitives.size(), 1u);
  return t.value->primitives[0];
}

float dot3(const float* a, const float* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Triangles (decoded) holding both endpoints of edge e by position: their normals.
std::vector<const float*> faces_at(const DecodedPrimitive& p, std::size_t e) {
  const float* a = &p.positions[3 * p.edge_lines[2 * e]];
  const float* b = &p.positions[3 * p.edge_lines[2 * e + 1]];
  auto same = [](const float* x, const float* y) {
    return std::fabs(x[0] - y[0]) < 1e-4f && std::fabs(x[1] - y[1]) < 1e-4f && std::fabs(x[2] - y[2]) < 1e-4f;
  };
  std::vector<const float*> out;
  for (std::size_t t = 0; t < p.indices.size(); t += 3) {
    int ha = 0, hb = 0;
    for (int k = 0; k < 3; ++k) {
      ha += same(&p.positions[3 * p.indices[t + k]], a);
      hb += same(&p.positions[3 * p.indices[t + k]], b);
    }
    if (ha && hb) out.push_back(&p.normals[3 * p.indices[t]]);
  }
  return out;
}

// Every edge: a decoded triangle edge; normal A and B each the normal of a
// triangle at the edge (within the 8-bit octahedral error, < 1°).
void expect_edges_match_triangles(const DecodedPrimitive& p) {
  ASSERT_EQ(p.edge_lines.size(), 2 * p.edge_info.size());
  EXPECT_EQ(test::outline_pairs_not_triangle_edges(p.indices, p.edge_lines), 0u);
  for (std::size_t e = 0; e < p.edge_info.size(); ++e) {
    const auto faces = faces_at(p, e);
    ASSERT_FALSE(faces.empty()) << e;
    for (int k = 0; k < 2; ++k) {
      float best = -2;
      for (const float* n : faces) best = std::max(best, dot3(n, &p.edge_normals[6 * e + 3 * k]));
      EXPECT_GT(best, std::cos(1.0 * M_PI / 180)) << "edge " << e << " normal " << k;
    }
  }
}

std::map<int, int> class_counts(const DecodedPrimitive& p, bool smooth) {
  std::map<int, int> n;
  for (uint16_t i : p.edge_info)
    if (((i >> 3) & 1) == smooth) ++n[i & 7];
  return n;
}

// A closed solid from polygons (CCW seen from outside), flat normals, fans.
void add_face(Mesh& m, std::vector<std::array<float, 3>> pts, uint32_t fid) {
  const auto& a = pts[0];
  const auto& b = pts[1];
  const auto& c = pts[2];
  float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  float n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const float l = std::sqrt(dot3(n, n));
  const uint32_t base = static_cast<uint32_t>(m.vertex_count());
  for (const auto& p : pts) {
    m.positions.insert(m.positions.end(), p.begin(), p.end());
    m.normals.insert(m.normals.end(), {n[0] / l, n[1] / l, n[2] / l});
    m.feature_ids.push_back(fid);
  }
  for (uint32_t k = 1; k + 1 < pts.size(); ++k) m.indices.insert(m.indices.end(), {base, base + k, base + k + 1});
}

}  // namespace

TEST(NprEdges, BoxesDecodeOntoTrianglesWithClasses) {
  const TileContent c = test::boxes(4);
  const DecodedPrimitive p = decode(c);
  ASSERT_EQ(p.edge_info.size(), c.edges.lines.size() / 2);  // no smooth seams on boxes
  EXPECT_EQ(p.edge_lines, p.outline);
  expect_edges_match_triangles(p);
  // per box: 4 footprint, 4 eaves (flat roof rim), 4 wall corners
  const auto n = class_counts(p, false);
  EXPECT_EQ(n.at(5), 16);
  EXPECT_EQ(n.at(3), 16);
  EXPECT_EQ(n.at(4), 16);
  for (std::size_t e = 0; e < p.edge_info.size(); ++e)  // box edges are right angles
    EXPECT_NEAR(dot3(&p.edge_normals[6 * e], &p.edge_normals[6 * e + 3]), 0.0f, 0.02f) << e;
}

// The tile stores the outline accessor and a version, nothing more; the reader's
// records are the tiler-side derivation's, class for class and seed for seed.
TEST(NprEdges, StoredAsAMarkerAndDerivedAsTheTilerWould) {
  const TileContent c = test::boxes(3);
  auto glb = write_glb(c, {});
  ASSERT_TRUE(glb.ok());
  auto t = read_glb_bytes(*glb.value);
  ASSERT_TRUE(t.ok()) << t.errors.front();
  EXPECT_EQ(t.value->gltf["meshes"][0]["primitives"][0]["extensions"]["MERIAN_npr_edges"],
            nlohmann::json({{"indices", 4}, {"version", 2}}));
  const EdgeRecords r = derive_edge_records(c);
  EXPECT_EQ(t.value->primitives[0].edge_info, r.info);
}

TEST(NprEdges, SeedsAreStableAndSpread) {
  const TileContent c = test::boxes(6);
  const DecodedPrimitive a = decode(c), b = decode(c);
  EXPECT_EQ(a.edge_info, b.edge_info);
  std::set<int> seeds;
  for (uint16_t i : a.edge_info) seeds.insert(i >> 4);
  EXPECT_GT(seeds.size(), a.edge_info.size() * 9 / 10);  // 72 edges into 4096 values
  // The seed depends on the building, not on its place in the tile: the same
  // box with another feature id (and tile neighbours) keeps its seeds.
  TileContent one = test::boxes(1);
  one.features[0].source_id = c.features[3].source_id;
  const DecodedPrimitive s = decode(one);
  std::multiset<int> in_tile, alone;
  for (std::size_t e = 0; e < a.edge_info.size(); ++e)
    if (a.feature_ids[a.edge_lines[2 * e]] == 3) in_tile.insert(a.edge_info[e] >> 4);
  for (uint16_t i : s.edge_info) alone.insert(i >> 4);
  EXPECT_EQ(in_tile, alone);
}

TEST(NprEdges, PyramidRoofHasHipsAndEaves) {
  TileContent c;
  const float s = 10, h = 5, top = 9;  // glTF y up
  const std::array<float, 3> q[4] = {{0, 0, 0}, {s, 0, 0}, {s, 0, -s}, {0, 0, -s}};  // CCW from above
  auto up = [&](std::array<float, 3> p, float y) { p[1] = y; return p; };
  for (int k = 0; k < 4; ++k) add_face(c.mesh, {q[k], q[(k + 1) % 4], up(q[(k + 1) % 4], h), up(q[k], h)}, 0);
  const std::array<float, 3> apex{s / 2, top, -s / 2};
  for (int k = 0; k < 4; ++k) add_face(c.mesh, {up(q[k], h), up(q[(k + 1) % 4], h), apex}, 0);
  add_face(c.mesh, {q[3], q[2], q[1], q[0]}, 0);
  c.features.push_back({});
  c.features[0].source_id = "way/1";
  derive_edges(c.mesh, 0, {}, c.edges);
  const DecodedPrimitive p = decode(c);
  expect_edges_match_triangles(p);
  const auto n = class_counts(p, false);
  EXPECT_EQ(n.at(1), 4);  // hips
  EXPECT_EQ(n.at(3), 4);  // eaves
  EXPECT_EQ(n.at(4), 4);  // wall corners
  EXPECT_EQ(n.at(5), 4);  // footprint
  EXPECT_TRUE(class_counts(p, true).empty());
}

TEST(NprEdges, RoundTowerSeamsAreSmoothSilhouetteCandidates) {
  Building b;
  b.source_id = "way/7";
  b.height = 20;
  Polygon poly;
  const int n = 24;  // 15° between neighbouring walls: below the 30° crease angle
  for (int k = 0; k < n; ++k)
    poly.outer.push_back({10 * std::cos(2 * M_PI * k / n), 10 * std::sin(2 * M_PI * k / n)});
  b.footprint.push_back(poly);
  TileContent c;
  std::vector<uint32_t> scratch;
  ASSERT_TRUE(extrude_lod1(b, {0, 0, 0}, 0, c.mesh, scratch));
  c.features.push_back({});
  c.features[0].source_id = b.source_id;
  derive_edges(c.mesh, 0, {}, c.edges);
  const DecodedPrimitive p = decode(c);
  expect_edges_match_triangles(p);
  const auto smooth = class_counts(p, true);
  EXPECT_EQ(smooth.size(), 1u);
  EXPECT_EQ(smooth.at(4), n);  // every vertical seam, as a wall corner candidate
  const auto hard = class_counts(p, false);
  EXPECT_EQ(hard.at(3), n);  // top rim
  EXPECT_EQ(hard.at(5), n);  // bottom rim
  EXPECT_EQ(hard.count(4), 0u);
}
