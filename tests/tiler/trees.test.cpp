// Trees (src/model/trees.cpp, tree_prototypes.cpp, src/pipeline/build_tree_tile.cpp,
// the instanced glb and its reader): the fixture tests/data/tiler/trees.osm has
// tree nodes (a tagged height, none, a bad one, a genus, a leaf_type), tree rows
// sharing nodes with a tree node and with each other, a row clipped by the
// extract, a wood with a building inside and a scrub area. Expected counts are
// read from the fixture's text, not written here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "merian/pipeline.h"
#include "merian/tile_reader.h"
#include "merian/tiler.h"
#include "run_helpers.h"

using namespace merian;
using json = nlohmann::json;

namespace {

const std::string kFixture = test::data("trees.osm");

// The fixture's trees, counted from its XML text: natural=tree nodes, and the
// distinct nodes of tree_row ways that are in the file and no tree node.
struct Expected {
  std::set<std::string> tree_nodes, row_nodes;
  std::set<std::string> clipped_rows;  // rows with a node missing from the file
};
Expected expected_trees() {
  std::ifstream in(kFixture);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  Expected e;
  std::set<std::string> nodes;
  const std::regex node(R"re(<node id="(\d+)"[^>]*?(/>|>([\s\S]*?)</node>))re"),
      way(R"re(<way id="(\d+)"[^>]*>([\s\S]*?)</way>)re"), nd(R"re(<nd ref="(\d+)"/>)re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), node); it != std::sregex_iterator(); ++it) {
    nodes.insert((*it)[1]);
    if ((*it)[3].str().find(R"(k="natural" v="tree")") != std::string::npos) e.tree_nodes.insert((*it)[1]);
  }
  for (auto it = std::sregex_iterator(text.begin(), text.end(), way); it != std::sregex_iterator(); ++it) {
    const std::string body = (*it)[2];
    if (body.find(R"(k="natural" v="tree_row")") == std::string::npos) continue;
    for (auto r = std::sregex_iterator(body.begin(), body.end(), nd); r != std::sregex_iterator(); ++r) {
      const std::string ref = (*r)[1];
      if (!nodes.count(ref)) e.clipped_rows.insert("way/" + (*it)[1].str());
      else if (!e.tree_nodes.count(ref)) e.row_nodes.insert(ref);
    }
  }
  return e;
}

struct Planted {
  SourceData src;
  Frame frame;
  std::vector<Building> buildings;
  std::vector<Tree> trees;
  TreeStats stats;
};
Planted plant(const TreeOptions& opt = {}, bool shuffle = false) {
  Planted p;
  auto r = read_osm(kFixture);
  EXPECT_TRUE(r.ok());
  p.src = std::move(*r.value);
  p.frame = make_frame(p.src);
  Counters invalid;
  for (const auto& b : p.src.buildings) p.buildings.push_back(build_building(b, p.frame, {}, {}, invalid));
  if (shuffle) {
    std::mt19937 g(7);
    std::shuffle(p.src.trees.begin(), p.src.trees.end(), g);
    std::shuffle(p.src.areas.begin(), p.src.areas.end(), g);
  }
  p.trees = plant_trees(p.src, p.frame, Ground{}, p.buildings, opt, p.stats);
  return p;
}

Ring area_ring(const Planted& p, const std::string& id) {
  for (const auto& a : p.src.areas)
    if (a.source_id == id) {
      Ring r;
      to_enu(p.frame, a.outers.front(), r);
      return r;
    }
  ADD_FAILURE() << "no area " << id;
  return {};
}

bool inside(const Ring& r, Vec2 p) {
  bool in = false;
  for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++)
    if ((r[i].y > p.y) != (r[j].y > p.y) && p.x < (r[j].x - r[i].x) * (p.y - r[i].y) / (r[j].y - r[i].y) + r[i].x) in = !in;
  return in;
}

double ring_area(const Ring& r) {
  double a = 0;
  for (std::size_t i = 0; i < r.size(); ++i) a += r[i].x * r[(i + 1) % r.size()].y - r[(i + 1) % r.size()].x * r[i].y;
  return std::fabs(a / 2);
}

TilerOptions run_options(const std::string& name) {
  TilerOptions opt;
  opt.inputs = {kFixture};
  opt.output = test::fresh_dir(name);
  opt.threads = 1;
  return opt;
}

std::vector<std::string> tree_tiles(const std::string& dir) {
  std::vector<std::string> out;
  if (!std::filesystem::exists(dir + "/tiles/trees")) return out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir + "/tiles/trees"))
    if (e.path().extension() == ".glb") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(Trees, EveryInputTreeOnceRowNodesDeduplicated) {
  const Expected e = expected_trees();
  ASSERT_FALSE(e.tree_nodes.empty());
  ASSERT_FALSE(e.row_nodes.empty());
  const Planted p = plant();
  EXPECT_EQ(p.stats.nodes, static_cast<long>(e.tree_nodes.size()));
  EXPECT_EQ(p.stats.rows, static_cast<long>(e.row_nodes.size()));
  std::set<std::string> ids;
  for (const auto& t : p.trees) EXPECT_TRUE(ids.insert(t.source_id).second) << t.source_id << " planted twice";
  for (const auto& n : e.tree_nodes) EXPECT_TRUE(ids.count("node/" + n)) << n;
  // a clipped row is reported, its nodes in the extract still planted
  std::set<std::string> incomplete;
  for (const auto& i : p.src.tree_incomplete) incomplete.insert(i.id);
  EXPECT_EQ(incomplete, e.clipped_rows);
  EXPECT_TRUE(std::is_sorted(p.trees.begin(), p.trees.end(), [](const Tree& a, const Tree& b) { return a.source_id < b.source_id; }));
}

TEST(Trees, ScatteredInsideTheAreaOutsideEveryFootprint) {
  const Planted p = plant();
  ASSERT_EQ(p.buildings.size(), 1u);
  const Ring wood = area_ring(p, "way/200"), scrub = area_ring(p, "way/400");
  const Ring& house = p.buildings[0].footprint.at(0).outer;
  long in_wood = 0, in_scrub = 0;
  for (const auto& t : p.trees) {
    if (t.source != Tree::area) continue;
    const Vec2 at{t.at.x, t.at.y};
    EXPECT_FALSE(inside(house, at)) << t.source_id << " stands in the building";
    const bool w = inside(wood, at), s = inside(scrub, at);
    EXPECT_TRUE(w || s) << t.source_id << " outside its area";
    in_wood += w, in_scrub += s;
    if (s) EXPECT_EQ(t.kind, TreeKind::shrub) << t.source_id;
  }
  EXPECT_GT(p.stats.in_footprint, 0) << "the building covers part of the wood";
  EXPECT_EQ(in_wood + in_scrub, p.stats.scattered);
  // about the density: one per 100 m² of wood outside the house, one per 100 m² of scrub
  const double wood_n = (ring_area(wood) - ring_area(house)) / 100, scrub_n = ring_area(scrub) / 100;
  EXPECT_NEAR(in_wood, wood_n, 0.25 * wood_n);
  EXPECT_NEAR(in_scrub, scrub_n, 0.25 * scrub_n + 1);
  EXPECT_EQ(p.stats.areas, 2);
}

TEST(Trees, MaxPerAreaScattersSparserNotCutOff) {
  TreeOptions opt;
  opt.max_per_area = 6;
  const Planted p = plant(opt);
  const Ring wood = area_ring(p, "way/200");
  Box all, wood_box;
  long n = 0;
  for (const auto& v : wood) wood_box.add(Vec3{v.x, v.y, 0});
  for (const auto& t : p.trees)
    if (t.source == Tree::area && inside(wood, {t.at.x, t.at.y})) ++n, all.add(t.at);
  EXPECT_GT(n, 0);
  EXPECT_LE(n, 6);
  EXPECT_GE(p.stats.sparser, 1);
  // spread over the area, not the first rows of the grid
  EXPECT_GT(all.hi.y - all.lo.y, 0.4 * (wood_box.hi.y - wood_box.lo.y));
}

TEST(Trees, HeightsFromTagsElseSeededAndBadTagsCounted) {
  const Planted p = plant();
  std::map<std::string, const Tree*> by;
  for (const auto& t : p.trees) by[t.source_id] = &t;
  ASSERT_TRUE(by.count("node/1") && by.count("node/3") && by.count("node/4") && by.count("node/2"));
  EXPECT_DOUBLE_EQ(by["node/1"]->height, 12);
  EXPECT_DOUBLE_EQ(by["node/4"]->height, 15);
  EXPECT_EQ(by["node/4"]->kind, TreeKind::conifer);  // genus Pinus
  EXPECT_EQ(by["node/2"]->kind, TreeKind::conifer);  // leaf_type needleleaved
  EXPECT_EQ(by["node/1"]->kind, TreeKind::broadleaf);
  // "very tall": counted, and the tree still stands with a seeded height
  EXPECT_EQ(p.stats.invalid_tags.get("height"), 1);
  EXPECT_GT(by["node/3"]->height, 1);
  for (const auto& [id, t] : by) {
    if (id.rfind("way/100/", 0) == 0) {
      EXPECT_DOUBLE_EQ(t->height, 8) << id;  // the row's height tag
    }
    EXPECT_GT(t->crown, 0) << id;
    EXPECT_GE(t->yaw, 0) << id;
    EXPECT_LT(t->yaw, 2 * 3.14159266) << id;
  }
}

TEST(Trees, SeedsComeFromIdsNotFromInputOrder) {
  const Planted a = plant(), b = plant({}, true);
  ASSERT_EQ(a.trees.size(), b.trees.size());
  for (std::size_t i = 0; i < a.trees.size(); ++i) {
    EXPECT_EQ(a.trees[i].source_id, b.trees[i].source_id);
    EXPECT_EQ(a.trees[i].height, b.trees[i].height);
    EXPECT_EQ(a.trees[i].crown, b.trees[i].crown);
    EXPECT_EQ(a.trees[i].yaw, b.trees[i].yaw);
    EXPECT_EQ(a.trees[i].at.x, b.trees[i].at.x);
  }
  // the hash is fixed (FNV-1a 64 then splitmix64): a change would move every tree of every tileset
  EXPECT_NE(tree_seed("node/1"), tree_seed("node/2"));
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : std::string("way/9/t12")) h = (h ^ c) * 0x100000001b3ULL;
  EXPECT_EQ(tree_seed("way/9/t12"), splitmix64(h));
}

TEST(Trees, PrototypesAreClosedSolids) {
  for (int k = 0; k < kTreeKinds; ++k) {
    const Mesh& m = tree_prototype(static_cast<TreeKind>(k));
    ASSERT_GT(m.indices.size(), 0u);
    Mesh sv;
    const ShadowStats s = derive_shadow_volumes(m, {}, sv);
    EXPECT_EQ(s.left_out, 0) << tree_kind_name(static_cast<TreeKind>(k));
    EXPECT_EQ(s.repaired, 0) << tree_kind_name(static_cast<TreeKind>(k));
    EXPECT_GT(s.casters, 0);
    // unit height, unit crown diameter (its polygon's corners on the unit circle), the foot at the origin
    float lo[3] = {1e9f, 1e9f, 1e9f}, hi[3] = {-1e9f, -1e9f, -1e9f};
    for (std::size_t i = 0; i < m.positions.size(); ++i) lo[i % 3] = std::min(lo[i % 3], m.positions[i]), hi[i % 3] = std::max(hi[i % 3], m.positions[i]);
    EXPECT_NEAR(lo[1], 0, 1e-6);
    EXPECT_NEAR(hi[1], 1, 1e-6);
    EXPECT_NEAR(std::max(hi[0] - lo[0], hi[2] - lo[2]), 1, 0.03);
  }
}

// The run: instances drawn (decoded through the one reader) equal the input's trees.
TEST(Trees, InstancesDrawnEqualTreesInTheInput) {
  const Expected e = expected_trees();
  TilerOptions opt = run_options("trees_run");
  auto r = run_tiler(opt);
  ASSERT_TRUE(r.ok()) << r.errors.front();
  const json& rep = r.value->report["trees"];
  const Planted p = plant();
  EXPECT_EQ(rep["by_source"]["nodes"].get<long>(), static_cast<long>(e.tree_nodes.size()));
  EXPECT_EQ(rep["by_source"]["rows"].get<long>(), static_cast<long>(e.row_nodes.size()));
  EXPECT_EQ(rep["planted"].get<std::size_t>(), p.trees.size());
  EXPECT_EQ(rep["drawn"], rep["planted"]);
  EXPECT_EQ(rep["incomplete"].size(), e.clipped_rows.size());
  EXPECT_EQ(rep["invalid_tags"]["height"].get<long>(), 1);
  std::size_t drawn = 0, bytes = 0;
  std::set<std::string> ids;
  const auto files = tree_tiles(opt.output);
  ASSERT_FALSE(files.empty());
  EXPECT_EQ(files.size(), rep["tiles"].get<std::size_t>());
  for (const auto& f : files) {
    bytes += std::filesystem::file_size(f);
    auto t = read_glb_file(f);
    ASSERT_TRUE(t.ok()) << t.errors.front();
    const DecodedTile& d = *t.value;
    EXPECT_EQ(d.properties["class"], "building");
    for (const auto& b : d.properties["properties"]["building"])
      EXPECT_TRUE(b == "tree:conifer" || b == "tree:broadleaf" || b == "tree:shrub") << b;
    const std::size_t rows = d.properties["count"];
    std::set<uint32_t> fids;
    for (const auto& prim : d.primitives) {
      fids.insert(prim.feature_ids.begin(), prim.feature_ids.end());
      EXPECT_FALSE(prim.edge_info.empty()) << f;
      EXPECT_EQ(prim.surfaces.size(), prim.positions.size() / 3) << f;
    }
    EXPECT_EQ(fids.size(), rows) << f << ": every row drawn";
    EXPECT_EQ(*fids.rbegin(), rows - 1);
    EXPECT_FALSE(d.shadow_volume.indices.empty()) << f;
    drawn += rows;
    for (const auto& s : d.properties["properties"]["source_id"]) ids.insert(s.get<std::string>());
    const auto req = d.gltf["extensionsRequired"], used = d.gltf["extensionsUsed"];
    EXPECT_NE(std::find(req.begin(), req.end(), "EXT_mesh_gpu_instancing"), req.end());
    for (const char* x : {"EXT_mesh_gpu_instancing", "EXT_instance_features", "MERIAN_shadow_volume"})
      EXPECT_NE(std::find(used.begin(), used.end(), x), used.end()) << x;
    // each tree stands on the ground (the plane z = 0: y = 0 of the tile frame, within its curvature)
    // and is as tall as its row says
    std::map<uint32_t, std::pair<float, float>> span;
    for (const auto& prim : d.primitives)
      for (std::size_t v = 0; v < prim.feature_ids.size(); ++v) {
        auto& s = span.try_emplace(prim.feature_ids[v], 1e9f, -1e9f).first->second;
        s.first = std::min(s.first, prim.positions[3 * v + 1]), s.second = std::max(s.second, prim.positions[3 * v + 1]);
      }
    for (const auto& [fid, s] : span) {
      EXPECT_NEAR(s.first, 0, 0.05) << f << " row " << fid;
      EXPECT_NEAR(s.second - s.first, d.properties["properties"]["height"][fid].get<double>(), 0.05) << f << " row " << fid;
    }
  }
  EXPECT_EQ(drawn, p.trees.size());
  EXPECT_EQ(ids.size(), p.trees.size());
  EXPECT_EQ(bytes, rep["glb_bytes"].get<std::size_t>());
  // the tree tiles hang under the root (refine ADD), each with a transform and box
  bool found = false;
  std::function<void(const json&)> walk = [&](const json& t) {
    if (t.contains("content") && t["content"]["uri"].get<std::string>().rfind("tiles/trees/", 0) == 0) {
      found = true;
      EXPECT_TRUE(t.contains("transform"));
    }
    for (const auto& k : t.value("children", json::array())) walk(k);
  };
  walk(test::read_back(opt.output).tileset["root"]);
  EXPECT_TRUE(found);
}

TEST(Trees, TwoRunsAreByteIdentical) {
  TilerOptions a = run_options("trees_a"), b = run_options("trees_b");
  b.threads = 2;
  ASSERT_TRUE(run_tiler(a).ok());
  ASSERT_TRUE(run_tiler(b).ok());
  const auto fa = tree_tiles(a.output), fb = tree_tiles(b.output);
  ASSERT_EQ(fa.size(), fb.size());
  ASSERT_FALSE(fa.empty());
  const auto ta = test::files_of(a.output), tb = test::files_of(b.output);
  for (const auto& [rel, bytes] : ta)
    if (rel.rfind("tiles/", 0) == 0 || rel == "tileset.json") {
      EXPECT_EQ(bytes, tb.at(rel)) << rel;
    }
}

TEST(Trees, NoTreesOption) {
  TilerOptions opt = run_options("trees_none");
  opt.trees.enabled = false;
  auto r = run_tiler(opt);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.value->report.contains("trees"));
  EXPECT_TRUE(tree_tiles(opt.output).empty());
}
