// CityJSON reader (tiler/src/io/read_cityjson.cpp): transform, reprojection
// from EPSG:7415's horizontal part, footprints from GroundSurfaces (or the
// lowest faces), roofType → roof:shape, eaves/ridge → height/roof:height,
// BuildingParts, and the refusals (bad vertex index, no transform, unknown
// CRS). Fixtures: tests/data/tiler/cityjson_*.json (written by hand for
// these tests); the Den Haag model when present.
#include <gtest/gtest.h>

#include <map>

#include "../../tiler/src/model/geometry2d.h"
#include "denhaag_data.h"
#include "merian/cityjson.h"
#include "merian/pipeline.h"
#include "merian/tiler.h"
#include "run_helpers.h"

using namespace merian;

namespace {

const std::string data = MERIAN_TEST_DATA "/tiler/";

std::map<std::string, const SourceBuilding*> by_id(const SourceData& d) {
  std::map<std::string, const SourceBuilding*> m;
  for (const auto& b : d.buildings) m[b.source_id] = &b;
  return m;
}

std::string tag(const SourceBuilding& b, const char* k) {
  const std::string* v = b.tags.find(k);
  return v ? *v : "<none>";
}

}  // namespace

TEST(CityJson, ReadsBuildingsPartsAndTags) {
  auto r = read_input(data + "cityjson_small.city.json");
  ASSERT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors.front());
  const auto m = by_id(*r.value);
  ASSERT_EQ(m.size(), 5u);  // B1 (outline of its parts), B1_1, B1_2, B2, B3
  ASSERT_EQ(r.value->incomplete.size(), 1u);
  EXPECT_EQ(r.value->incomplete[0].id, "B4");
  EXPECT_NE(r.value->incomplete[0].reason.find("no Solid"), std::string::npos);

  const SourceBuilding& gable = *m.at("B1_1");
  EXPECT_TRUE(gable.is_part);
  EXPECT_EQ(tag(gable, "building:part"), "yes");
  EXPECT_EQ(tag(gable, "roof:shape"), "gabled");
  EXPECT_EQ(tag(gable, "height"), "9.500");
  EXPECT_EQ(tag(gable, "roof:height"), "3.500");
  EXPECT_EQ(tag(gable, "ele"), "3.000");
  EXPECT_EQ(tag(*m.at("B1_2"), "roof:shape"), "flat");
  EXPECT_EQ(tag(*m.at("B1_2"), "roof:height"), "<none>");  // eaves = ridge
  EXPECT_EQ(tag(*m.at("B2"), "roof:shape"), "pyramidal");  // 1070 pavilion
  EXPECT_FALSE(m.at("B2")->is_part);
  EXPECT_EQ(tag(*m.at("B3"), "roof:shape"), "<none>");      // 1130 combination
  EXPECT_EQ(tag(*m.at("B3"), "height"), "7.000");
  EXPECT_EQ(m.at("B1")->outers.size(), 2u);                 // its two parts
  EXPECT_EQ(tag(*m.at("B1"), "height"), "9.500");

  // reprojection: RD New (78500, 457900) is 76.5 km west, 5.1 km south of
  // the RD origin (Amersfoort, 5.3876 E 52.1552 N); sizes survive
  const LonLat p = gable.outers[0][0];
  EXPECT_NEAR(p.lon, 4.271, 0.01);
  EXPECT_NEAR(p.lat, 52.103, 0.01);
  const Frame f = make_frame(*r.value);
  Counters inv;
  const Building b = build_building(gable, f, RepairOptions{}, HeightOptions{}, inv);
  EXPECT_NEAR(b.area, 80.0, 0.2);  // 10 × 8 m
  EXPECT_TRUE(b.fallbacks.empty()) << b.fallbacks.front();  // rings closed by the reader
  EXPECT_NEAR(b.height, 9.5, 1e-9);
  EXPECT_NEAR(b.roof.height, 3.5, 1e-9);
  // without semantics the footprint is the face at the lowest z
  const Building b3 = build_building(*m.at("B3"), f, RepairOptions{}, HeightOptions{}, inv);
  EXPECT_NEAR(b3.area, 48.0, 0.2);
}

TEST(CityJson, ModelKeepsSurfacesAndPicksTheLod) {
  auto r = read_cityjson_model(data + "cityjson_small.city.json");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value->epsg, 7415);
  for (const auto& o : r.value->objects) {
    if (o.id != "B2") continue;
    EXPECT_EQ(o.lod, "2");  // LoD2 over the LoD1 solid beside it
    std::map<Surface, int> n;
    for (const auto& s : o.surfaces) n[s.kind]++;
    EXPECT_EQ(n[Surface::roof], 2);
    EXPECT_EQ(n[Surface::wall], 4);
    EXPECT_EQ(n[Surface::ground], 1);
  }
}

TEST(CityJson, DetectsByContentAndReadsVersion11) {
  EXPECT_TRUE(is_cityjson(data + "cityjson_v11.json"));
  EXPECT_FALSE(is_cityjson(data + "building_parts.geojson"));
  auto r = read_input(data + "cityjson_v11.json");  // urn:ogc:def:crs:EPSG::7415
  ASSERT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors.front());
  EXPECT_EQ(r.value->buildings.size(), 5u);
}

TEST(CityJson, RefusesBrokenFilesWithTheReason) {
  auto bad = read_input(data + "cityjson_bad_index.city.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.errors.front().find("CityObject 'B2'"), std::string::npos) << bad.errors.front();
  EXPECT_NE(bad.errors.front().find("out of range"), std::string::npos) << bad.errors.front();
  auto nt = read_input(data + "cityjson_no_transform.city.json");
  ASSERT_FALSE(nt.ok());
  EXPECT_NE(nt.errors.front().find("transform"), std::string::npos) << nt.errors.front();
  auto crs = read_input(data + "cityjson_unknown_crs.city.json");
  ASSERT_FALSE(crs.ok());
  EXPECT_NE(crs.errors.front().find("unknown CRS"), std::string::npos) << crs.errors.front();
  auto missing = read_input(data + "no_such_file.city.json");
  EXPECT_FALSE(missing.ok());
}

TEST(CityJson, EndToEndRunMarksTheOutlineRepresentedByParts) {
  TilerOptions opt;
  opt.inputs = {data + "cityjson_small.city.json"};
  opt.output = test::fresh_dir("cityjson_small");
  opt.roofs.skeleton_workers = 0;
  auto r = run_tiler(opt);
  ASSERT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors.front());
  const auto back = test::read_back(opt.output);
  EXPECT_TRUE(back.errors.empty());
  EXPECT_EQ(back.report["counts"]["buildings_out"], 5);
  EXPECT_EQ(back.report["counts"]["represented_by_parts"], 1);
  EXPECT_EQ(back.report["counts"]["incomplete"], 1);
  EXPECT_EQ(back.features_not_closed, 0u);
  ASSERT_TRUE(back.features.count("B1_1"));
  EXPECT_EQ(back.features.at("B1_1").row["roof_shape"], "gabled");
  EXPECT_FALSE(back.features.at("B1").geometry);
}

TEST(CityJson, DenHaagModel) {
  std::string why;
  const std::string path = test::denhaag_city_json(why);
  if (path.empty()) GTEST_SKIP() << "Den Haag city model not available: " << why;
  auto r = read_input(path);
  ASSERT_TRUE(r.ok()) << r.errors.front();
  std::size_t parts = 0, buildings = 0, gabled = 0;
  for (const auto& b : r.value->buildings) {
    (b.is_part ? parts : buildings)++;
    if (b.is_part && b.tags.find("roof:shape") && *b.tags.find("roof:shape") == "gabled") ++gabled;
  }
  EXPECT_EQ(buildings, 844u);
  EXPECT_EQ(parts, 1653u);
  EXPECT_EQ(gabled, 289u);  // roofType 1030
  EXPECT_TRUE(r.value->incomplete.empty());
  const Frame f = make_frame(*r.value);
  EXPECT_NEAR(f.lon0, 4.273, 0.01);  // Scheveningen
  EXPECT_NEAR(f.lat0, 52.104, 0.01);
}
