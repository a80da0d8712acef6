// Shadow-volume meshes (tiler/src/derive/shadow_volumes.cpp): the
// light-independent form extruded on the CPU exactly as shaders/ does (a
// vertex whose face looks away from the sun moves along -L, here by a finite
// distance D so that volumes can be measured) must give closed, outward
// volumes of the swept solid for any sun; broken casters are repaired or left
// out; the primitive survives Draco and the reader.
#include <gtest/gtest.h>

#include <cmath>

#include "merian/pipeline.h"
#include "merian/shadow_volume.h"
#include "merian/tile_reader.h"
#include "test_meshes.h"

using namespace merian;

namespace {

// CPU twin of the vertex shader's extrusion (finite D instead of w = 0).
std::vector<float> extrude(const Mesh& sv, const double L[3], double D) {
  std::vector<float> p = sv.positions;
  for (std::size_t v = 0; v < sv.vertex_count(); ++v) {
    const float* n = &sv.normals[3 * v];
    if (n[0] * L[0] + n[1] * L[1] + n[2] * L[2] < 0)
      for (int k = 0; k < 3; ++k) p[3 * v + k] -= static_cast<float>(L[k] * D);
  }
  return p;
}

// The triangles that are not degenerate after extrusion (positions compared exactly).
std::vector<uint32_t> non_degenerate(const std::vector<float>& p, const std::vector<uint32_t>& idx) {
  auto same = [&](uint32_t a, uint32_t b) {
    return p[3 * a] == p[3 * b] && p[3 * a + 1] == p[3 * b + 1] && p[3 * a + 2] == p[3 * b + 2];
  };
  std::vector<uint32_t> out;
  for (std::size_t t = 0; t < idx.size(); t += 3) {
    const uint32_t a = idx[t], b = idx[t + 1], c = idx[t + 2];
    if (same(a, b) || same(b, c) || same(a, c)) continue;
    out.insert(out.end(), {a, b, c});
  }
  return out;
}

void unit(double v[3]) {
  const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int k = 0; k < 3; ++k) v[k] /= l;
}

}  // namespace

TEST(ShadowVolumes, BoxHasCapsAndOneQuadPerCreaseEdge) {
  const TileContent c = test::boxes(3);
  Mesh sv;
  const ShadowStats st = derive_shadow_volumes(c.mesh, {}, sv);
  EXPECT_EQ(st.casters, 3);
  EXPECT_EQ(st.left_out, 0);
  EXPECT_EQ(st.repaired, 0);
  EXPECT_EQ(st.quads, 3 * 12);  // a box's 12 edges; the faces' diagonals are coplanar
  EXPECT_EQ(sv.indices.size(), c.mesh.indices.size() + 6 * 36u);
  EXPECT_EQ(sv.vertex_count(), c.mesh.vertex_count());  // quads reuse the caps' vertices
}

TEST(ShadowVolumes, ExtrudedVolumeIsClosedAndSweepsTheBoxForAnySun) {
  const float s = 10;
  const TileContent c = test::boxes(1, s);
  Mesh sv;
  derive_shadow_volumes(c.mesh, {}, sv);
  const double D = 1000;
  // glTF frame: y up. Suns from high to grazing, and exactly parallel to walls.
  const double suns[][3] = {{0.3, 0.9, 0.2}, {-0.5, 0.5, 0.7}, {0.9, 0.05, -0.3}, {1, 0.2, 0}, {0, 1, 0}, {0.6, 0.8, 0}};
  for (const auto& sun : suns) {
    double L[3] = {sun[0], sun[1], sun[2]};
    unit(L);
    const auto p = extrude(sv, L, D);
    const auto tris = non_degenerate(p, sv.indices);
    const test::ClosedCheck cc = test::check_closed(p, sv.feature_ids, tris);
    EXPECT_EQ(cc.edges_not_twice, 0u) << L[0] << " " << L[1] << " " << L[2];
    EXPECT_EQ(cc.edges_same_direction, 0u);
    // swept solid: box + D × its area projected along L
    const double expect = s * s * s + D * s * s * (std::fabs(L[0]) + std::fabs(L[1]) + std::fabs(L[2]));
    EXPECT_NEAR(cc.volume, expect, expect * 1e-4) << L[0] << " " << L[1] << " " << L[2];
  }
}

TEST(ShadowVolumes, MissingFaceIsLeftOutAndCounted) {
  TileContent c = test::boxes(2);
  // drop the first box's first triangle pair (one face): an open box
  c.mesh.indices.erase(c.mesh.indices.begin(), c.mesh.indices.begin() + 6);
  Mesh sv;
  std::vector<uint32_t> left;
  const ShadowStats st = derive_shadow_volumes(c.mesh, {}, sv, &left);
  EXPECT_EQ(st.casters, 1);
  EXPECT_EQ(st.left_out, 1);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0], 0u);
  for (uint32_t f : sv.feature_ids) EXPECT_EQ(f, 1u);
  EXPECT_FALSE(closed_two_manifold({0, 1, 2}));
  EXPECT_TRUE(closed_two_manifold({0, 1, 2, 0, 2, 1}));
}

TEST(ShadowVolumes, HairlineCrackIsWelded) {
  TileContent c = test::boxes(1);
  // move one vertex of one face by 0.2 mm: exact welding sees a crack
  c.mesh.positions[0] += 0.0002f;
  Mesh sv;
  const ShadowStats st = derive_shadow_volumes(c.mesh, {}, sv);
  EXPECT_EQ(st.casters, 1);
  EXPECT_EQ(st.repaired, 1);
  EXPECT_EQ(st.left_out, 0);
  ShadowOptions no_repair;
  no_repair.weld = 0;
  Mesh sv2;
  EXPECT_EQ(derive_shadow_volumes(c.mesh, no_repair, sv2).left_out, 1);
}

TEST(ShadowVolumes, GlbRoundTripKeepsAClosedVolume) {
  TileContent c = test::boxes(4);
  derive_shadow_volumes(c.mesh, {}, c.shadow);
  auto glb = write_glb(c, {});
  ASSERT_TRUE(glb.ok()) << glb.errors.front();
  auto tile = read_glb_bytes(*glb.value);
  ASSERT_TRUE(tile.ok()) << tile.errors.front();
  const auto& t = *tile.value;
  ASSERT_EQ(t.primitives.size(), 1u);  // viewers draw the buildings only
  const auto& sv = t.shadow_volume;
  ASSERT_FALSE(sv.indices.empty());
  EXPECT_EQ(sv.indices.size(), c.shadow.indices.size());
  EXPECT_EQ(sv.feature_ids.size(), sv.positions.size() / 3);
  for (uint32_t f : sv.feature_ids) EXPECT_LT(f, 4u);
  // used, never required; the shadow mesh is not in the scene's node
  const auto& used = t.gltf["extensionsUsed"];
  EXPECT_NE(std::find(used.begin(), used.end(), "MERIAN_shadow_volume"), used.end());
  for (const auto& r : t.gltf["extensionsRequired"]) EXPECT_NE(r, "MERIAN_shadow_volume");
  EXPECT_EQ(t.gltf["nodes"].size(), 1u);
  EXPECT_EQ(t.gltf["nodes"][0]["mesh"], 0);
  // decoded: still closed after extrusion (quantisation keeps equal positions equal)
  Mesh d;
  d.positions = sv.positions, d.normals = sv.normals, d.feature_ids = sv.feature_ids, d.indices = sv.indices;
  double L[3] = {0.4, 0.8, -0.3};
  unit(L);
  const auto p = extrude(d, L, 500);
  const auto cc = test::check_closed(p, d.feature_ids, non_degenerate(p, d.indices));
  EXPECT_EQ(cc.edges_not_twice, 0u);
  EXPECT_EQ(cc.edges_same_direction, 0u);
  EXPECT_GT(cc.volume, 0);
}

namespace {

// The shadow primitive's accessors describe the decoded mesh (glTF 2.0 §5.1.1,
// KHR_draco_mesh_compression: counts and POSITION min/max of what Draco gives back),
// although the writer takes them from the encoder instead of decoding.
void expect_accessors_match_decoded(const DecodedTile& t) {
  const auto& sv = t.shadow_volume;
  const auto& prim = t.gltf["meshes"][1]["primitives"][0];
  const auto& pos = t.gltf["accessors"][prim["attributes"]["POSITION"].get<int>()];
  EXPECT_EQ(pos["count"], sv.positions.size() / 3);
  EXPECT_EQ(t.gltf["accessors"][prim["attributes"]["NORMAL"].get<int>()]["count"], sv.normals.size() / 3);
  EXPECT_EQ(t.gltf["accessors"][prim["attributes"]["_FEATURE_ID_0"].get<int>()]["count"], sv.feature_ids.size());
  EXPECT_EQ(t.gltf["accessors"][prim["indices"].get<int>()]["count"], sv.indices.size());
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (std::size_t i = 0; i < sv.positions.size(); ++i)
    lo[i % 3] = std::min(lo[i % 3], sv.positions[i]), hi[i % 3] = std::max(hi[i % 3], sv.positions[i]);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(pos["min"][k].get<float>(), lo[k]) << "axis " << k;
    EXPECT_EQ(pos["max"][k].get<float>(), hi[k]) << "axis " << k;
  }
}

}  // namespace

TEST(ShadowVolumes, AccessorsDescribeTheDecodedVolume) {
  TileContent c = test::boxes(4, 7.3f, 11.1f);
  derive_shadow_volumes(c.mesh, {}, c.shadow);
  auto glb = write_glb(c, {});
  ASSERT_TRUE(glb.ok()) << glb.errors.front();
  auto tile = read_glb_bytes(*glb.value);
  ASSERT_TRUE(tile.ok()) << tile.errors.front();
  expect_accessors_match_decoded(*tile.value);
}

// What Draco changes on the way: two tetrahedra sharing one vertex (edgebreaker
// splits the non-manifold vertex, so there are more decoded points than written)
// and a triangle with a repeated vertex whose third vertex lies far outside
// (edgebreaker drops the degenerate face, and its far vertex with it).
TEST(ShadowVolumes, AccessorsFollowDracoSplitsAndDroppedFaces) {
  TileContent c = test::boxes(1);
  Mesh& s = c.shadow;
  s = Mesh{};
  const float apex[3] = {0, 0, 0};
  auto tetra = [&](float dx, uint32_t fid) {
    const uint32_t base = static_cast<uint32_t>(s.vertex_count());
    const float p[4][3] = {{apex[0], apex[1], apex[2]}, {dx, 0, 1}, {dx, 1, -1}, {dx, -1, -1}};
    for (const auto& v : p) {
      s.positions.insert(s.positions.end(), v, v + 3);
      s.normals.insert(s.normals.end(), {0, 1, 0});
      s.feature_ids.push_back(fid);
    }
    s.indices.insert(s.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3, base, base + 3, base + 1,
                                       base + 1, base + 3, base + 2});
  };
  tetra(2.5f, 0);
  tetra(-3.25f, 0);
  // the shared apex: both tetrahedra use vertex 0
  for (std::size_t t = 12; t < s.indices.size(); ++t)
    if (s.indices[t] == 4) s.indices[t] = 0;
  const uint32_t far = static_cast<uint32_t>(s.vertex_count());
  s.positions.insert(s.positions.end(), {400, 300, -200});
  s.normals.insert(s.normals.end(), {0, 1, 0});
  s.feature_ids.push_back(0);
  s.indices.insert(s.indices.end(), {1, 1, far});
  auto glb = write_glb(c, {});
  ASSERT_TRUE(glb.ok()) << glb.errors.front();
  auto tile = read_glb_bytes(*glb.value);
  ASSERT_TRUE(tile.ok()) << tile.errors.front();
  expect_accessors_match_decoded(*tile.value);
  // 7 distinct used vertices written (the apex shared), 8 decoded: the apex split in two
  EXPECT_EQ(tile.value->shadow_volume.positions.size() / 3, 8u);
  for (float v : tile.value->shadow_volume.positions) EXPECT_LT(std::abs(v), 100.0f) << "the degenerate face's far vertex was decoded";
}
