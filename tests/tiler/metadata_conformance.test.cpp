// The EXT_structural_metadata layout checker (metadata_conformance.h): a tile
// the writer makes passes; each spec violation, planted in a copy of it, is
// reported. End-to-end runs (run_helpers.cpp read_back) apply it to every tile
// of every test tileset.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>

#include "merian/pipeline.h"
#include "metadata_conformance.h"
#include "test_meshes.h"

using namespace merian;
using json = nlohmann::json;

namespace {

struct Glb {
  json gltf;
  std::vector<uint8_t> bin;
};

Glb split(const std::vector<uint8_t>& glb) {
  uint32_t json_len, bin_len;
  std::memcpy(&json_len, glb.data() + 12, 4);
  std::memcpy(&bin_len, glb.data() + 20 + json_len, 4);
  Glb g;
  g.gltf = json::parse(glb.begin() + 20, glb.begin() + 20 + json_len);
  g.bin.assign(glb.begin() + 28 + json_len, glb.begin() + 28 + json_len + bin_len);
  return g;
}

std::vector<uint8_t> join(const Glb& g) {
  std::string text = g.gltf.dump();
  while (text.size() % 4) text.push_back(' ');
  std::vector<uint8_t> out;
  auto u32 = [&](uint32_t v) {
    uint8_t b[4];
    std::memcpy(b, &v, 4);
    out.insert(out.end(), b, b + 4);
  };
  u32(0x46546C67);
  u32(2);
  u32(static_cast<uint32_t>(28 + text.size() + g.bin.size()));
  u32(static_cast<uint32_t>(text.size()));
  u32(0x4E4F534A);
  out.insert(out.end(), text.begin(), text.end());
  u32(static_cast<uint32_t>(g.bin.size()));
  u32(0x004E4942);
  out.insert(out.end(), g.bin.begin(), g.bin.end());
  return out;
}

// Three boxes with every kind of column: non-empty and empty strings, scalars,
// levels known and unknown, a variable-length array (entrances: two doors, none, one).
std::vector<uint8_t> written_tile() {
  TileContent c = test::boxes(3);
  c.features[0].name = "Ateneum";
  c.features[0].entrances = {12, -34, 56, 78};
  c.features[2].entrances = {-5, 5};
  c.features[1].levels = 4;
  c.features[2].fallbacks = "default_height";
  auto glb = write_glb(c, {});
  EXPECT_TRUE(glb.ok()) << glb.errors.front();
  return *glb.value;
}

json& table(Glb& g) { return g.gltf["extensions"]["EXT_structural_metadata"]["propertyTables"][0]; }
json& view_of(Glb& g, const char* property, const char* key) {
  return g.gltf["bufferViews"][table(g)["properties"][property][key].get<int>()];
}

// The checker's messages for the written tile after `plant` changed it.
std::vector<std::string> planted(const std::function<void(Glb&)>& plant) {
  Glb g = split(written_tile());
  plant(g);
  return test::check_structural_metadata(join(g));
}

bool mentions(const std::vector<std::string>& errors, const std::string& what) {
  for (const auto& e : errors)
    if (e.find(what) != std::string::npos) return true;
  return false;
}

std::string all(const std::vector<std::string>& errors) {
  std::string s;
  for (const auto& e : errors) s += e + "\n";
  return s;
}

}  // namespace

TEST(MetadataConformance, WrittenTileConforms) {
  const auto errors = test::check_structural_metadata(written_tile());
  EXPECT_TRUE(errors.empty()) << all(errors);
}

TEST(MetadataConformance, StringValuesLongerThanTheLastOffset) {
  // The defect the official validator found: strings all empty, values 1 byte.
  std::size_t n = 0;
  const auto e = planted([&](Glb& g) {
    auto& v = view_of(g, "name", "values");
    n = v["byteLength"];
    v["byteLength"] = n + 1;
  });
  EXPECT_TRUE(mentions(e, "'name' values: byteLength " + std::to_string(n + 1) + " but the last string offset is " + std::to_string(n))) << all(e);
}

TEST(MetadataConformance, ZeroLengthBufferView) {
  const auto e = planted([](Glb& g) { view_of(g, "name", "values")["byteLength"] = 0; });
  EXPECT_TRUE(mentions(e, "byteLength 0")) << all(e);
}

// Bytes per string offset of a property (the writer takes the smallest type that fits).
std::size_t offset_size(Glb& g, const char* prop) {
  const std::string t = table(g)["properties"][prop].value("stringOffsetType", "UINT32");
  return t == "UINT8" ? 1 : t == "UINT16" ? 2 : 4;
}

TEST(MetadataConformance, CountDisagreesWithTheColumns) {
  std::size_t os = 0;
  const auto e = planted([&](Glb& g) { os = offset_size(g, "source_id"), table(g)["count"] = 4; });
  EXPECT_TRUE(mentions(e, "'height' values: byteLength 12, expected 16")) << all(e);
  EXPECT_TRUE(mentions(e, "'source_id' stringOffsets: byteLength " + std::to_string(4 * os) + ", expected (4 + 1) × " +
                              std::to_string(os) + " = " + std::to_string(5 * os))) << all(e);
}

TEST(MetadataConformance, MisalignedView) {
  const auto e = planted([](Glb& g) {
    auto& v = view_of(g, "levels", "values");
    v["byteOffset"] = v["byteOffset"].get<std::size_t>() + 1;
  });
  EXPECT_TRUE(mentions(e, "is not a multiple of its component size 2")) << all(e);
  const auto e8 = planted([](Glb& g) {
    auto& v = view_of(g, "height", "values");
    v["byteOffset"] = v["byteOffset"].get<std::size_t>() + 4;
  });
  EXPECT_TRUE(mentions(e8, "is not 8-byte aligned")) << all(e8);
}

TEST(MetadataConformance, ViewPastTheBinChunk) {
  const auto e = planted([](Glb& g) { view_of(g, "height", "values")["byteOffset"] = g.bin.size(); });
  EXPECT_TRUE(mentions(e, "runs past the")) << all(e);
}

TEST(MetadataConformance, StringOffsetsDecreaseOrDoNotStartAtZero) {
  const auto e = planted([](Glb& g) {
    const std::size_t os = offset_size(g, "source_id");
    const auto& v = view_of(g, "source_id", "stringOffsets");
    const std::size_t at = v["byteOffset"].get<std::size_t>() + os;
    const uint32_t big = 250;  // fits every offset type, beyond the next offset
    std::memcpy(g.bin.data() + at, &big, os);
  });
  EXPECT_TRUE(mentions(e, "offsets decrease at 2")) << all(e);
  const auto e0 = planted([](Glb& g) {
    const std::size_t os = offset_size(g, "source_id");
    const auto& v = view_of(g, "source_id", "stringOffsets");
    const uint32_t one = 1;
    std::memcpy(g.bin.data() + v["byteOffset"].get<std::size_t>(), &one, os);
  });
  EXPECT_TRUE(mentions(e0, "first offset 1, expected 0")) << all(e0);
}

TEST(MetadataConformance, InvalidUtf8) {
  const auto e = planted([](Glb& g) { g.bin[view_of(g, "source_id", "values")["byteOffset"].get<std::size_t>()] = 0xFF; });
  EXPECT_TRUE(mentions(e, "'source_id' values: not UTF-8")) << all(e);
}

TEST(MetadataConformance, OptionalPropertyWithoutDefault) {
  const auto e = planted([](Glb& g) {
    g.gltf["extensions"]["EXT_structural_metadata"]["schema"]["classes"]["building"]["properties"]["levels"].erase("default");
  });
  EXPECT_TRUE(mentions(e, "'levels': optional, so it needs both a noData and a default")) << all(e);
}

TEST(MetadataConformance, NoDataOutOfRangeOrOnARequiredProperty) {
  const auto e = planted([](Glb& g) {
    auto& props = g.gltf["extensions"]["EXT_structural_metadata"]["schema"]["classes"]["building"]["properties"];
    props["levels"]["noData"] = 40000;
    props["height"]["noData"] = -1;
  });
  EXPECT_TRUE(mentions(e, "'levels': noData 40000 does not fit")) << all(e);
  EXPECT_TRUE(mentions(e, "'height': a required property may have neither noData nor default")) << all(e);
}

TEST(MetadataConformance, RequiredPropertyMissingAndUnknownProperty) {
  const auto e = planted([](Glb& g) {
    auto& props = table(g)["properties"];
    props["colour"] = props["source_id"];
    props.erase("source_id");
  });
  EXPECT_TRUE(mentions(e, "'source_id': required but not in the table")) << all(e);
  EXPECT_TRUE(mentions(e, "'colour': not defined in class 'building'")) << all(e);
}

TEST(MetadataConformance, FeatureCountBeyondTheTable) {
  const auto e = planted([](Glb& g) {
    g.gltf["meshes"][0]["primitives"][0]["extensions"]["EXT_mesh_features"]["featureIds"][0]["featureCount"] = 9;
  });
  EXPECT_TRUE(mentions(e, "featureCount 9 exceeds the table's 3 rows")) << all(e);
}

TEST(MetadataConformance, ArrayOffsetsCountElementsInTheSmallestType) {
  // the entrances column as written: 3 VEC2 INT16 elements (12 bytes), offsets 0, 2, 2, 3
  Glb g = split(written_tile());
  EXPECT_EQ(table(g)["properties"]["entrances"]["arrayOffsetType"], "UINT8");
  EXPECT_EQ(view_of(g, "entrances", "values")["byteLength"], 12);
  EXPECT_EQ(view_of(g, "entrances", "arrayOffsets")["byteLength"], 4);
  // offsets that decrease, a last offset beyond the values, a wider type than needed
  const auto e = planted([](Glb& g) { g.bin[view_of(g, "entrances", "arrayOffsets")["byteOffset"].get<std::size_t>() + 2] = 1; });
  EXPECT_TRUE(mentions(e, "'entrances' arrayOffsets: offsets decrease at 2 (2 → 1)")) << all(e);
  const auto e2 = planted([](Glb& g) { g.bin[view_of(g, "entrances", "arrayOffsets")["byteOffset"].get<std::size_t>() + 3] = 4; });
  EXPECT_TRUE(mentions(e2, "'entrances' values: byteLength 12, expected 16 for 4 values")) << all(e2);
  const auto e3 = planted([](Glb& g) {
    auto& p = table(g)["properties"]["entrances"];
    p["arrayOffsetType"] = "UINT16";
    g.gltf["bufferViews"][p["arrayOffsets"].get<int>()]["byteLength"] = 8;
    const std::size_t at = g.gltf["bufferViews"][p["arrayOffsets"].get<int>()]["byteOffset"];
    const uint16_t wide[4] = {0, 2, 2, 3};  // the view's 8-byte padding holds them
    std::memcpy(g.bin.data() + at, wide, 8);
  });
  EXPECT_TRUE(mentions(e3, "'entrances' arrayOffsets: arrayOffsetType UINT16 but the last offset 3 fits in 1 byte(s)")) << all(e3);
  // noData / default of an array property must be arrays of its elements
  const auto e4 = planted([](Glb& g) {
    auto& def = g.gltf["extensions"]["EXT_structural_metadata"]["schema"]["classes"]["building"]["properties"]["entrances"];
    def["noData"] = "";
    def["default"] = json::array({json::array({1, 40000})});
  });
  EXPECT_TRUE(mentions(e4, "'entrances': noData \"\" does not fit")) << all(e4);
  EXPECT_TRUE(mentions(e4, "'entrances': default [[1,40000]] does not fit")) << all(e4);
}
