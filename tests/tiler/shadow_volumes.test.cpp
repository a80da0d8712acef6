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
  // derived by the reader from the decoded primitive: the tiler's volume, triangle for triangle
  EXPECT_EQ(sv.indices.size(), c.shadow.indices.size());
  EXPECT_EQ(sv.positions.size(), c.shadow.positions.size());
  EXPECT_EQ(sv.feature_ids, c.shadow.feature_ids);
  for (uint32_t f : sv.feature_ids) EXPECT_LT(f, 4u);
  // a marker on the drawn primitive, used, never required; no mesh of its own
  const auto& used = t.gltf["extensionsUsed"];
  EXPECT_NE(std::find(used.begin(), used.end(), "MERIAN_shadow_volume"), used.end());
  for (const auto& r : t.gltf["extensionsRequired"]) EXPECT_NE(r, "MERIAN_shadow_volume");
  EXPECT_EQ(t.gltf["meshes"].size(), 1u);
  EXPECT_EQ(t.gltf["meshes"][0]["primitives"][0]["extensions"]["MERIAN_shadow_volume"], nlohmann::json({{"version", 2}}));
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

// A tile without the marker (shadows off, or no caster) has no volume; a
// version-1 marker (the volume as a mesh of its own) is refused by name.
TEST(ShadowVolumes, ReaderDerivesOnlyWhereMarked) {
  TileContent c = test::boxes(2);
  auto plain = write_glb(c, {});
  ASSERT_TRUE(plain.ok());
  auto t = read_glb_bytes(*plain.value);
  ASSERT_TRUE(t.ok()) << t.errors.front();
  EXPECT_TRUE(t.value->shadow_volume.indices.empty());
  EXPECT_FALSE(t.value->gltf["meshes"][0]["primitives"][0]["extensions"].contains("MERIAN_shadow_volume"));

  derive_shadow_volumes(c.mesh, {}, c.shadow);
  auto glb = write_glb(c, {});
  ASSERT_TRUE(glb.ok());
  std::vector<uint8_t> bytes = *glb.value;
  const std::string v2 = "\"MERIAN_shadow_volume\":{\"version\":2}";
  std::string text(bytes.begin(), bytes.end());
  const auto at = text.find(v2);
  ASSERT_NE(at, std::string::npos);
  bytes[at + v2.size() - 2] = '1';
  auto old = read_glb_bytes(bytes);
  ASSERT_FALSE(old.ok());
  EXPECT_NE(old.errors.front().find("MERIAN_shadow_volume: version 2 expected"), std::string::npos) << old.errors.front();
}
