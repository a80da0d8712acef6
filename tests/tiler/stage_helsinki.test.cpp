// End to end on the real Helsinki extract (data/osm/Helsinki.osm.pbf,
// © OpenStreetMap contributors, ODbL): building objects counted here with our
// own osmium handler, independent of the tiler's reader; every one is a
// feature or listed incomplete; reruns are byte-identical.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <set>

#include <osmium/handler.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/visitor.hpp>

#include "run_helpers.h"

using namespace merian;

namespace {

// A building object: a way, or a type=multipolygon relation, tagged
// building=* or building:part=* with a value other than "no".
struct CountBuildings : osmium::handler::Handler {
  std::set<std::string> ids;
  static bool tagged(const osmium::TagList& t) {
    for (const char* k : {"building", "building:part"})
      if (const char* v = t.get_value_by_key(k); v && std::strcmp(v, "no") != 0) return true;
    return false;
  }
  void way(const osmium::Way& w) {
    if (tagged(w.tags())) ids.insert("way/" + std::to_string(w.id()));
  }
  void relation(const osmium::Relation& r) {
    const char* type = r.tags().get_value_by_key("type");
    if (type && std::strcmp(type, "multipolygon") == 0 && tagged(r.tags()))
      ids.insert("relation/" + std::to_string(r.id()));
  }
};

std::set<std::string> helsinki_buildings() {
  CountBuildings h;
  osmium::io::Reader reader{MERIAN_HELSINKI_PBF, osmium::osm_entity_bits::way | osmium::osm_entity_bits::relation};
  osmium::apply(reader, h);
  reader.close();
  return h.ids;
}

class Helsinki : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    TilerOptions opt;
    opt.inputs = {MERIAN_HELSINKI_PBF};
    opt.output = test::fresh_dir("helsinki");
    auto r = run_tiler(opt);
    ASSERT_TRUE(r.errors.empty()) << r.errors.front();
    dir_ = new std::string(opt.output);
    back_ = new test::ReadBack(test::read_back(opt.output));
  }
  static void TearDownTestSuite() {
    delete back_;
    delete dir_;
  }
  static std::string* dir_;
  static test::ReadBack* back_;
};
std::string* Helsinki::dir_ = nullptr;
test::ReadBack* Helsinki::back_ = nullptr;

}  // namespace

TEST_F(Helsinki, EveryBuildingObjectIsAFeatureOrIncomplete) {
  const auto in = helsinki_buildings();
  ASSERT_GT(in.size(), 100u);
  const auto& b = *back_;
  ASSERT_TRUE(b.errors.empty()) << b.errors.front();
  EXPECT_EQ(b.duplicate_ids, 0u);
  std::set<std::string> out, incomplete;
  for (const auto& [id, f] : b.features) out.insert(id);
  for (const auto& i : b.report["incomplete"]) {
    incomplete.insert(i["id"].get<std::string>());
    EXPECT_FALSE(i["reason"].get<std::string>().empty());
  }
  EXPECT_EQ(out.size() + incomplete.size(), in.size());
  std::set<std::string> all = out;
  all.insert(incomplete.begin(), incomplete.end());
  EXPECT_EQ(all, in);
  // objects clipped at the extract's border exist in this extract
  EXPECT_GT(incomplete.size(), 0u);
  const auto& c = b.report["counts"];
  EXPECT_EQ(c["buildings_in"], in.size());
  EXPECT_EQ(c["buildings_out"], out.size());
  EXPECT_EQ(c["incomplete"], incomplete.size());
  EXPECT_EQ(c["tiles"], b.tiles.size());
  EXPECT_EQ(c["triangles"], b.triangles);
  EXPECT_EQ(c["outline_edges"], b.outline_pairs);
}

TEST_F(Helsinki, MeshesClosedAndOutlinesOnDecodedTriangleEdges) {
  EXPECT_GT(back_->outline_pairs, 1000u);
  EXPECT_EQ(back_->outline_not_triangle_edges, 0u);
  EXPECT_EQ(back_->features_not_closed, 0u);
  EXPECT_EQ(back_->features_negative_volume, 0u);
}

TEST_F(Helsinki, TilesetIsConsistent) {
  const auto& ts = back_->tileset;
  EXPECT_EQ(ts["asset"]["version"], "1.1");
  std::set<std::string> uris;
  std::function<void(const nlohmann::json&)> walk = [&](const nlohmann::json& t) {
    if (t.contains("content")) uris.insert(t["content"]["uri"].get<std::string>());
    if (t.contains("children"))
      for (const auto& k : t["children"]) walk(k);
  };
  walk(ts["root"]);
  EXPECT_EQ(uris, std::set<std::string>(back_->tiles.begin(), back_->tiles.end()));
  // root transform is ENU→ECEF at the data's centre: its translation lies on
  // the WGS84 ellipsoid near Helsinki (|ECEF| ≈ 6.36e6 m at 60°N)
  const auto& m = ts["root"]["transform"];
  const double r = std::sqrt(std::pow(m[12].get<double>(), 2) + std::pow(m[13].get<double>(), 2) + std::pow(m[14].get<double>(), 2));
  EXPECT_NEAR(r, 6.3618e6, 2e3);
}

TEST_F(Helsinki, RerunIsByteIdentical) {
  TilerOptions opt;
  opt.inputs = {MERIAN_HELSINKI_PBF};
  opt.output = test::fresh_dir("helsinki-again");
  opt.threads = 1;  // scheduling must not matter either
  ASSERT_TRUE(run_tiler(opt).errors.empty());
  auto a = test::files_of(*dir_), b = test::files_of(opt.output);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [rel, bytes] : a) {
    ASSERT_TRUE(b.count(rel)) << rel;
    if (rel == "report.json") {
      // timings are the one part that may differ
      auto ja = nlohmann::json::parse(bytes), jb = nlohmann::json::parse(b[rel]);
      ja.erase("timings_ms"), jb.erase("timings_ms");
      EXPECT_EQ(ja, jb);
    } else {
      EXPECT_TRUE(bytes == b[rel]) << rel << " differs between runs";
    }
  }
}

TEST_F(Helsinki, BytesPerBuildingWithinBudget) {
  const double per = back_->report["counts"]["glb_bytes"].get<double>() / back_->report["counts"]["buildings_out"].get<double>();
  EXPECT_LE(per, 1024.0);
}
