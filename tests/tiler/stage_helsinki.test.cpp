// End to end on the real Helsinki extract (data/osm/Helsinki.osm.pbf,
// © OpenStreetMap contributors, ODbL): building objects counted here with our
// own osmium handler, independent of the tiler's reader; every one is a
// feature or listed incomplete; reruns are byte-identical.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <cstring>
#include <set>

#include <osmium/handler.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/visitor.hpp>

#include "merian/pipeline.h"
#include "merian/shadow_volume.h"
#include "run_helpers.h"

using namespace merian;

// Per-part budgets in bytes per building (BytesPerBuildingPerPartWithinBudget), each the
// measurement on this extract with default options plus a little headroom. Measured
// 2026-12-13: geometry (main Draco buffer) 182.7, outline 138.8, npr_edges 152.6,
// shadow (volume Draco buffer) 432.4, properties 66.2, container (JSON chunk, headers,
// padding) 50.1, surfaces 13.0 — total 1,035.7; with the roof_colour property 1,043.4.
// 2026-12-17: the edge records and shadow volumes are derived by the readers (0 bytes),
// string offsets take the smallest type, Draco encodes at speed 0 — total 382.2
// (geometry and surfaces 146.2 together, outline 138.9, properties 54.6, container 42.5).
// Then each tile got its own frame on the ellipsoid: vertices follow the curved surface,
// so fewer coordinates repeat exactly and geometry grew 134.6 -> 143.4 (total 391).
constexpr double BUDGET_GEOMETRY = 148, BUDGET_OUTLINE = 146, BUDGET_PROPERTIES = 58, BUDGET_CONTAINER = 46,
                 BUDGET_SURFACES = 14, BUDGET_TOTAL = 400;
// The façades' one stored column, entrances (docs/tile-format.md "Façades"), has its own
// budget and counts in the total: the rest of their parameters is derived by the readers.
constexpr double BUDGET_FACADES = 40;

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
  EXPECT_EQ(c["tiles"], b.tiles.size() - b.ground_tiles - b.tree_tiles);
  EXPECT_GT(b.ground_tiles, 0u);
  EXPECT_EQ(b.report["ground"]["tiles"], b.ground_tiles);
  EXPECT_GT(b.tree_tiles, 0u);  // trees by default (docs/tile-format.md "Trees")
  EXPECT_EQ(b.report["trees"]["tiles"], b.tree_tiles);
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

namespace {

// Bytes of a .glb by part (docs/tile-format.md ".glb content"): the buffer views each
// part owns, read from the JSON chunk; `container` is the rest (JSON chunk, GLB and
// chunk headers, alignment padding).
struct GlbParts {
  double geometry = 0, outline = 0, npr_edges = 0, shadow = 0, properties = 0, container = 0, surfaces = 0;
};

void add_parts(const std::vector<uint8_t>& glb, GlbParts& p) {
  auto t = read_glb_bytes(glb);
  ASSERT_TRUE(t.ok()) << t.errors.front();
  const auto& g = t.value->gltf;
  auto view_bytes = [&](const nlohmann::json& v) { return g["bufferViews"][v.get<int>()]["byteLength"].get<double>(); };
  auto accessor_bytes = [&](const nlohmann::json& a) { return view_bytes(g["accessors"][a.get<int>()]["bufferView"]); };
  double views = 0;
  auto take = [&](double& part, double n) { part += n, views += n; };
  const auto& ext = g["meshes"][0]["primitives"][0]["extensions"];
  take(p.geometry, view_bytes(ext["KHR_draco_mesh_compression"]["bufferView"]));
  take(p.outline, accessor_bytes(ext["CESIUM_primitive_outline"]["indices"]));
  for (const char* k : {"normals", "info", "smoothIndices"})
    if (ext["MERIAN_npr_edges"].contains(k)) take(p.npr_edges, accessor_bytes(ext["MERIAN_npr_edges"][k]));
  if (g["meshes"].size() > 1)
    take(p.shadow, view_bytes(g["meshes"][1]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"]));
  for (const auto& [name, prop] : g["extensions"]["EXT_structural_metadata"]["propertyTables"][0]["properties"].items())
    for (const char* k : {"values", "stringOffsets"})
      if (prop.contains(k)) take(p.properties, view_bytes(prop[k]));
  p.container += static_cast<double>(glb.size()) - views;
}

}  // namespace

// Bytes per building, per part of the glb, on this extract with default options. Each
// tile is encoded as the run does (build_tile, write_glb) and once
// more without surface tags: that difference is what `_FEATURE_ID_1` costs (its share
// of the Draco buffer plus its accessor and featureIds entry in the JSON); every other
// part is measured on the tile without tags, i.e. as before surface tags.
// Figures and bounds: BUDGET_* at the top of this file.
TEST_F(Helsinki, BytesPerBuildingPerPartWithinBudget) {
  TilerOptions opt;
  opt.inputs = {MERIAN_HELSINKI_PBF};
  auto prepared = prepare(opt);
  ASSERT_TRUE(prepared.ok()) << prepared.errors.front();
  Prepared& P = *prepared.value;
  GlbParts parts;
  double total = 0, without_facades = 0, facades = 0;
  long doors = 0, entrances_in = 0;
  for (TileNode* leaf : tile_leaves(P.root)) {
    BuiltTile b = build_tile(*leaf, P.buildings, opt);
    TileContent& c = b.content;
    // into the tile's own frame, as the run does (docs/tile-format.md "Frames")
    const Mat4 tile = tile_frame(P.frame, {b.centre.x, b.centre.y});
    to_tile_frame(P.frame, b.centre, opt.encode.height_offset, tile, c.mesh);
    const std::size_t entrances = c.doors.feature_ids.size();
    ASSERT_EQ(entrances_to_rows(P.frame, b.centre, opt.encode.height_offset, tile, c), 0u) << "every door within the INT16 range";
    entrances_in += static_cast<long>(entrances);
    ASSERT_EQ(c.mesh.surfaces.size(), c.mesh.vertex_count()) << "every building tags its surfaces";
    // the façades' doors, the one façade column (docs/tile-format.md "Façades"): their own
    // budget; the other parts are measured without them
    auto with_doors = write_glb(c, opt.encode);
    ASSERT_TRUE(with_doors.ok());
    total += static_cast<double>(with_doors.value->size());
    for (auto& r : c.features) {
      doors += static_cast<long>(r.entrances.size() / 2);
      r.entrances.clear();
    }
    auto with = write_glb(c, opt.encode);
    facades += static_cast<double>(with_doors.value->size()) - static_cast<double>(with.value->size());
    c.mesh.surfaces.clear();
    auto without = write_glb(c, opt.encode);
    ASSERT_TRUE(with.ok() && without.ok());
    add_parts(*without.value, parts);
    parts.surfaces += static_cast<double>(with.value->size()) - static_cast<double>(without.value->size());
    without_facades += static_cast<double>(with.value->size());
  }
  const double n = back_->report["counts"]["buildings_out"].get<double>();
  EXPECT_EQ(total, back_->report["counts"]["glb_bytes"].get<double>()) << "the measurement encodes what the run wrote";
  const GlbParts per{parts.geometry / n, parts.outline / n, parts.npr_edges / n, parts.shadow / n,
                     parts.properties / n, parts.container / n, parts.surfaces / n};
  std::printf("bytes per building: geometry %.1f, outline %.1f, npr_edges %.1f, shadow %.1f, properties %.1f, "
              "container %.1f, surfaces %.1f; total %.1f\n",
              per.geometry, per.outline, per.npr_edges, per.shadow, per.properties, per.container, per.surfaces, total / n);
  EXPECT_LE(per.geometry, BUDGET_GEOMETRY);
  EXPECT_LE(per.outline, BUDGET_OUTLINE);
  EXPECT_EQ(per.npr_edges, 0) << "MERIAN_npr_edges stores nothing beside the outline";
  EXPECT_EQ(per.shadow, 0) << "the shadow volume has no mesh of its own";
  EXPECT_LE(per.properties, BUDGET_PROPERTIES);
  EXPECT_LE(per.container, BUDGET_CONTAINER);
  EXPECT_LE(per.surfaces, BUDGET_SURFACES);
  // the doors count in the total (issue 11's budget holds with the façades' column)
  EXPECT_LE(total / n, BUDGET_TOTAL);
  std::printf("façades: %ld doors, %.2f bytes per building (budget %.0f); total without them %.1f\n", doors, facades / n,
              BUDGET_FACADES, without_facades / n);
  EXPECT_GT(doors, 0) << "Helsinki's entrance nodes reach the tiles";
  EXPECT_EQ(doors, entrances_in) << "every entrance a row";
  EXPECT_EQ(doors, back_->report["counts"]["doors"].get<long>());
  EXPECT_EQ(back_->report["counts"]["doors_left_out"].get<long>(), 0);
  EXPECT_LE(facades / n, BUDGET_FACADES);
}

// Surface tags (_FEATURE_ID_1) agree with the geometry: a triangle's three vertices
// share one tag; roof faces face up, walls are vertical, ground faces face down.
TEST_F(Helsinki, SurfaceTagsMatchTheFaces) {
  std::size_t count[3] = {0, 0, 0};
  for (const auto& rel : back_->tiles) {
    if (rel.rfind("tiles/ground/", 0) == 0) continue;  // ground classes: tests/tiler/ground.test.cpp
    if (rel.rfind("tiles/trees/", 0) == 0) continue;   // instanced prototypes: tests/tiler/trees.test.cpp
    auto t = read_glb_file(*dir_ + "/" + rel);
    ASSERT_TRUE(t.ok()) << t.errors.front();
    const auto& fids = t.value->gltf["meshes"][0]["primitives"][0]["extensions"]["EXT_mesh_features"]["featureIds"];
    ASSERT_EQ(fids.size(), 2u) << rel;
    EXPECT_EQ(fids[1], nlohmann::json({{"attribute", 1}, {"featureCount", 3}, {"label", "surface"}}));
    const auto& p = t.value->primitives[0];
    ASSERT_EQ(p.surfaces.size(), p.positions.size() / 3) << rel;
    for (std::size_t i = 0; i < p.indices.size(); i += 3) {
      const uint32_t a = p.indices[i], b = p.indices[i + 1], c = p.indices[i + 2];
      const uint8_t s = p.surfaces[a];
      ASSERT_LE(s, 2u);
      EXPECT_TRUE(p.surfaces[b] == s && p.surfaces[c] == s) << rel << " triangle " << i / 3 << " mixes surfaces";
      ++count[s];
      // the face's normal from its (quantised) positions, where it is well defined
      const float* A = &p.positions[3 * a];
      const float* B = &p.positions[3 * b];
      const float* C = &p.positions[3 * c];
      const double u[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]}, v[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
      const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (uint32_t k : {a, b, c}) {
        const float ny = p.normals[3 * k + 1];  // glTF y is up
        if (s == 2) { EXPECT_GT(ny, 0.05f) << rel << " roof vertex " << k << " does not face up"; }
        if (s == 1) { EXPECT_LT(std::fabs(ny), 0.01f) << rel << " wall vertex " << k << " is not vertical"; }
        if (s == 0) { EXPECT_LT(ny, -0.999f) << rel << " ground vertex " << k << " does not face down"; }
      }
      if (len < 0.5) continue;  // below 0.25 m²: quantisation tilts slivers
      const double gy = n[1] / len;
      if (s == 2) { EXPECT_GT(gy, 0.05) << rel << " roof triangle " << i / 3; }
      if (s == 1) { EXPECT_LT(std::fabs(gy), 0.01) << rel << " wall triangle " << i / 3; }
      if (s == 0) { EXPECT_LT(gy, -0.999) << rel << " ground triangle " << i / 3; }
    }
  }
  EXPECT_GT(count[0], 0u);
  EXPECT_GT(count[1], count[0]);
  EXPECT_GT(count[2], 0u);
}
