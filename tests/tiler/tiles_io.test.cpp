// Writer + reader round trip on synthetic boxes: Draco geometry, feature ids,
// property table, and outline indices that still name triangle edges of the
// DECODED (reordered) Draco vertices.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "merian/pipeline.h"
#include "merian/tile_reader.h"
#include "test_meshes.h"

using namespace merian;

namespace {

DecodedTile round_trip(const TileContent& c, EncodeOptions opt = {}) {
  auto glb = write_glb(c, opt);
  EXPECT_TRUE(glb.ok()) << (glb.errors.empty() ? "" : glb.errors.front());
  auto tile = read_glb_bytes(*glb.value);
  EXPECT_TRUE(tile.ok()) << (tile.errors.empty() ? "" : tile.errors.front());
  return std::move(*tile.value);
}

}  // namespace

TEST(TilesIo, CubeRoundTripKeepsGeometryAndFeatures) {
  const TileContent c = test::boxes(1);
  const DecodedTile t = round_trip(c);
  ASSERT_EQ(t.primitives.size(), 1u);
  const auto& p = t.primitives[0];
  EXPECT_EQ(p.indices.size(), c.mesh.indices.size());
  EXPECT_EQ(p.positions.size() / 3, p.normals.size() / 3);
  EXPECT_EQ(p.feature_ids.size(), p.positions.size() / 3);
  // Every decoded position is within the quantisation error of a cube corner.
  for (std::size_t i = 0; i < p.positions.size(); ++i) {
    const float v = p.positions[i];
    EXPECT_LT(std::min(std::fabs(v), std::fabs(v - 10.0f)), 2e-3f) << i;
  }
  for (std::size_t i = 0; i < p.normals.size(); i += 3) {
    const float len = std::sqrt(p.normals[i] * p.normals[i] + p.normals[i + 1] * p.normals[i + 1] +
                                p.normals[i + 2] * p.normals[i + 2]);
    EXPECT_NEAR(len, 1.0f, 1e-3f);
  }
  EXPECT_EQ(t.properties["class"], "building");
  EXPECT_EQ(t.properties["count"], 1);
  EXPECT_EQ(t.properties["properties"]["source_id"][0], "way/100");
  EXPECT_FLOAT_EQ(t.properties["properties"]["height"][0].get<float>(), 10.0f);
}

TEST(TilesIo, OutlineIndicesAreDecodedTriangleEdges) {
  const TileContent c = test::boxes(7);
  const DecodedTile t = round_trip(c);
  const auto& p = t.primitives[0];
  ASSERT_EQ(p.outline.size(), c.edges.lines.size());
  EXPECT_EQ(test::outline_pairs_not_triangle_edges(p.indices, p.outline), 0u);
  // And each decoded pair spans the same segment as the original pair.
  std::multimap<uint32_t, std::pair<int, int>> unused;
  for (std::size_t i = 0; i < p.outline.size(); i += 2) {
    const float* a = &p.positions[3 * p.outline[i]];
    const float* b = &p.positions[3 * p.outline[i + 1]];
    const float* oa = &c.mesh.positions[3 * c.edges.lines[i]];
    const float* ob = &c.mesh.positions[3 * c.edges.lines[i + 1]];
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(a[k], oa[k], 2e-3f);
      EXPECT_NEAR(b[k], ob[k], 2e-3f);
    }
    EXPECT_EQ(p.feature_ids[p.outline[i]], c.mesh.feature_ids[c.edges.lines[i]]);
  }
}

TEST(TilesIo, FeatureIdsAndStringsSurvive) {
  const TileContent c = test::boxes(5);
  const DecodedTile t = round_trip(c);
  const auto& props = t.properties["properties"];
  for (std::size_t i = 0; i < c.features.size(); ++i) {
    EXPECT_EQ(props["source_id"][i], c.features[i].source_id);
    EXPECT_EQ(props["name"][i], c.features[i].name);
    EXPECT_EQ(props["levels"][i], c.features[i].levels);
    EXPECT_EQ(props["fallbacks"][i], c.features[i].fallbacks);
  }
  // Feature ids per vertex decode to integers and each box's vertices carry
  // its own id (x position tells the box).
  const auto& p = t.primitives[0];
  for (std::size_t v = 0; v < p.feature_ids.size(); ++v) {
    const int box = static_cast<int>(std::floor(p.positions[3 * v] / 15.0f + 0.01f));
    EXPECT_EQ(p.feature_ids[v], static_cast<uint32_t>(box));
  }
}

// EXT_mesh_features featureCount is the number of distinct feature ids of the
// vertices; a row without vertices (a building drawn by its parts) is in the table only.
TEST(TilesIo, FeatureCountCountsFeaturesWithVertices) {
  TileContent c = test::boxes(2);
  c.features.insert(c.features.begin() + 1, c.features[0]);
  c.features[1].source_id = "way/parts-only";
  for (auto& f : c.mesh.feature_ids)
    if (f == 1) f = 2;
  const DecodedTile t = round_trip(c);
  EXPECT_EQ(t.gltf["meshes"][0]["primitives"][0]["extensions"]["EXT_mesh_features"]["featureIds"][0]["featureCount"], 2);
  EXPECT_EQ(t.properties["count"], 3);
}

TEST(TilesIo, ContractFieldsInJson) {
  const DecodedTile t = round_trip(test::boxes(2));
  const auto& g = t.gltf;
  EXPECT_EQ(g["extensionsRequired"], nlohmann::json::array({"KHR_draco_mesh_compression"}));
  const auto& prim = g["meshes"][0]["primitives"][0];
  EXPECT_EQ(prim["mode"], 4);
  EXPECT_TRUE(prim["extensions"].contains("CESIUM_primitive_outline"));
  EXPECT_EQ(prim["extensions"]["EXT_mesh_features"]["featureIds"][0]["featureCount"], 2);
  EXPECT_EQ(g["materials"][0]["doubleSided"], false);
}

TEST(TilesIo, WriterIsDeterministic) {
  const TileContent c = test::boxes(9);
  auto a = write_glb(c, {});
  auto b = write_glb(c, {});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(*a.value, *b.value);
}

TEST(TilesIo, PositionBitsFollowTheContract) {
  // step extent/(2^bits-1) <= 2*error, smallest such, clamped to [10, 20]
  EXPECT_EQ(position_bits_for(1.0, 0.001), 10);
  EXPECT_EQ(position_bits_for(500.0, 0.001), 18);
  EXPECT_EQ(position_bits_for(1e9, 0.001), 20);
}

TEST(TilesIo, BrokenBytesAreErrorsNotCrashes) {
  std::vector<uint8_t> junk(100, 7);
  EXPECT_FALSE(read_glb_bytes(junk).ok());
  auto glb = write_glb(test::boxes(1), {});
  std::vector<uint8_t> cut(glb.value->begin(), glb.value->begin() + glb.value->size() / 2);
  EXPECT_FALSE(read_glb_bytes(cut).ok());
  EXPECT_FALSE(read_glb_file("/nonexistent.glb").ok());
}

namespace {

// The boxes with each vertex tagged as its face: top roof, bottom ground, sides wall
// (glTF y up).
TileContent tagged_boxes(int n) {
  TileContent c = test::boxes(n);
  for (std::size_t v = 0; v < c.mesh.vertex_count(); ++v) {
    const float ny = c.mesh.normals[3 * v + 1];
    c.mesh.surfaces.push_back(static_cast<uint8_t>(ny > 0.5f ? Surface::roof : ny < -0.5f ? Surface::ground : Surface::wall));
  }
  return c;
}

}  // namespace

TEST(TilesIo, SurfaceTagsRoundTrip) {
  const TileContent c = tagged_boxes(5);
  const DecodedTile t = round_trip(c);
  const auto& p = t.primitives[0];
  ASSERT_EQ(p.surfaces.size(), p.positions.size() / 3);
  std::size_t count[3] = {0, 0, 0};
  for (std::size_t v = 0; v < p.surfaces.size(); ++v) {
    const float ny = p.normals[3 * v + 1];
    const uint8_t want = ny > 0.5f ? 2 : ny < -0.5f ? 0 : 1;
    EXPECT_EQ(p.surfaces[v], want) << "vertex " << v;
    ++count[p.surfaces[v]];
  }
  EXPECT_GT(count[0], 0u);
  EXPECT_GT(count[1], 0u);
  EXPECT_GT(count[2], 0u);
  // EXT_mesh_features: the second set, attribute 1, no property table; Draco-compressed.
  const auto& prim = t.gltf["meshes"][0]["primitives"][0];
  EXPECT_EQ(prim["extensions"]["EXT_mesh_features"]["featureIds"][1],
            nlohmann::json({{"attribute", 1}, {"featureCount", 3}, {"label", "surface"}}));
  EXPECT_TRUE(prim["attributes"].contains("_FEATURE_ID_1"));
  EXPECT_TRUE(prim["extensions"]["KHR_draco_mesh_compression"]["attributes"].contains("_FEATURE_ID_1"));
  EXPECT_FALSE(t.gltf["accessors"][prim["attributes"]["_FEATURE_ID_1"].get<int>()].contains("bufferView"));
  // The outline still lands on decoded triangle edges.
  EXPECT_EQ(test::outline_pairs_not_triangle_edges(p.indices, p.outline), 0u);
}

TEST(TilesIo, WithoutSurfaceTagsThereIsNoSecondSet) {
  const DecodedTile t = round_trip(test::boxes(2));
  EXPECT_TRUE(t.primitives[0].surfaces.empty());
  const auto& prim = t.gltf["meshes"][0]["primitives"][0];
  EXPECT_FALSE(prim["attributes"].contains("_FEATURE_ID_1"));
  EXPECT_EQ(prim["extensions"]["EXT_mesh_features"]["featureIds"].size(), 1u);
}

TEST(TilesIo, BadSurfaceTagIsAnError) {
  TileContent c = tagged_boxes(1);
  c.mesh.surfaces[3] = kSurfaceCount;  // building surfaces and the ground classes are below it
  EXPECT_FALSE(write_glb(c, {}).ok());
}

