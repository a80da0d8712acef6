// Ground stage (src/model/ground*.cpp, src/pipeline/build_ground_tile.cpp):
// streets without a width, widths that are no metres, an open coastline
// clipped by the extract (either direction, in pieces), islands alone, water
// inside a park, overlapping areas, features across a tile border, input
// order, and the rules file's errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "merian/pipeline.h"
#include "merian/tile_reader.h"

using namespace merian;

namespace {

Box extent(double x0, double y0, double x1, double y1) {
  Box b;
  b.add(Vec3{x0, y0, 0});
  b.add(Vec3{x1, y1, 0});
  return b;
}

double ring_area(const Ring& r) {
  double a = 0;
  for (std::size_t i = 0; i < r.size(); ++i) a += r[i].x * r[(i + 1) % r.size()].y - r[(i + 1) % r.size()].x * r[i].y;
  return a / 2;
}

double area(const std::vector<Polygon>& ps) {
  double a = 0;
  for (const auto& p : ps) {
    a += ring_area(p.outer);
    for (const auto& h : p.holes) a += ring_area(h);
  }
  return a;
}

bool inside(const Ring& r, Vec2 p) {
  bool in = false;
  for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++)
    if ((r[i].y > p.y) != (r[j].y > p.y) && p.x < (r[j].x - r[i].x) * (p.y - r[i].y) / (r[j].y - r[i].y) + r[i].x) in = !in;
  return in;
}

bool covers(const std::vector<Polygon>& ps, Vec2 p) {
  for (const auto& poly : ps) {
    if (!inside(poly.outer, p)) continue;
    bool hole = false;
    for (const auto& h : poly.holes) hole = hole || inside(h, p);
    if (!hole) return true;
  }
  return false;
}

Line line(std::string kind, std::string id, std::vector<Vec2> pts, std::string width = "") {
  Line l;
  l.kind = std::move(kind);
  l.source_id = std::move(id);
  l.points = std::move(pts);
  l.width = std::move(width);
  return l;
}

GroundFeature square(std::string id, Surface cls, double x0, double y0, double x1, double y1) {
  GroundFeature f{std::move(id), cls, {{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}}}, {}};
  f.bounds = extent(x0, y0, x1, y1);
  return f;
}

std::vector<GroundFeature> features_of(const std::vector<Line>& lines, GroundStats& stats, std::vector<Incomplete>& inc) {
  return make_ground_features(lines, {}, Frame{}, Box{}, default_ground_rules(), GroundOptions{}, stats, inc);
}

// Area of each feature row's triangles in a ground tile (xz of the glTF frame).
std::vector<double> row_areas(const TileContent& c) {
  std::vector<double> a(c.features.size(), 0);
  const auto& p = c.mesh.positions;
  for (std::size_t t = 0; t + 2 < c.mesh.indices.size(); t += 3) {
    const uint32_t i = c.mesh.indices[t], j = c.mesh.indices[t + 1], k = c.mesh.indices[t + 2];
    // glTF z is south: the triangle's area in (x, -z)
    const double ax = p[3 * j] - p[3 * i], az = -(p[3 * j + 2] - p[3 * i + 2]);
    const double bx = p[3 * k] - p[3 * i], bz = -(p[3 * k + 2] - p[3 * i + 2]);
    a[c.mesh.feature_ids[i]] += 0.5 * (ax * bz - az * bx);
  }
  return a;
}

BuiltTile tile_of(const std::vector<GroundFeature>& fs, double x0, double y0, double size) {
  GroundTile t{0, 0, x0, y0, size, {}};
  for (uint32_t i = 0; i < fs.size(); ++i) t.features.push_back(i);
  return build_ground_tile(t, fs, default_ground_rules(), TilerOptions{});
}

}  // namespace

TEST(GroundRules, ConfigFileParsesAndRanksEveryClass) {
  const GroundRules& r = default_ground_rules();
  EXPECT_EQ(r.priority.size(), 6u);
  EXPECT_FALSE(r.lines.empty());
  EXPECT_FALSE(r.areas.empty());
  ASSERT_NE(ground_line_rule(r, "highway=residential"), nullptr);
  EXPECT_EQ(ground_line_rule(r, "highway=residential")->cls, Surface::street);
  EXPECT_EQ(ground_line_rule(r, "highway=residentia"), nullptr);
  EXPECT_EQ(ground_line_rule(r, "natural=coastline"), nullptr);
}

TEST(GroundRules, ErrorsNameTheMember) {
  EXPECT_NE(parse_ground_rules("[").errors.at(0).find("not JSON"), std::string::npos);
  const std::string classes = R"("classes": ["street", "rail", "pedestrian", "water", "green", "wood"])";
  auto r = parse_ground_rules("{" + classes + R"(, "priority": ["rail", "street", "pedestrian", "water", "wood", "lava"], "lines": [], "areas": []})");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].find("priority[5]"), std::string::npos) << r.errors[0];
  r = parse_ground_rules("{" + classes + R"(, "priority": ["rail", "street", "pedestrian", "water", "wood", "green"],
      "lines": [{"key": "highway", "value": "residential", "class": "street", "width": -1}], "areas": []})");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].find("lines[0].width"), std::string::npos) << r.errors[0];
  r = parse_ground_rules(R"({"classes": ["road"], "priority": [], "lines": [], "areas": []})");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.errors[0].find("classes"), std::string::npos) << r.errors[0];
}

TEST(GroundFeatures, StreetWithoutWidthTakesTheClassWidth) {
  GroundStats st;
  std::vector<Incomplete> inc;
  const double w = ground_line_rule(default_ground_rules(), "highway=residential")->width;
  auto fs = features_of({line("highway=residential", "way/1", {{0, 0}, {100, 0}})}, st, inc);
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_EQ(fs[0].source_id, "way/1");
  EXPECT_EQ(fs[0].cls, Surface::street);
  EXPECT_NEAR(area(fs[0].area), 100 * w, 1.0);  // flat ends
  EXPECT_EQ(st.width_tag, 0);
  EXPECT_TRUE(inc.empty());
}

TEST(GroundFeatures, WidthTagInMetresWinsOtherUnitsFallBack) {
  GroundStats st;
  std::vector<Incomplete> inc;
  const double w = ground_line_rule(default_ground_rules(), "highway=footway")->width;
  auto fs = features_of({line("highway=footway", "way/1", {{0, 0}, {100, 0}}, "12 m"),
                         line("highway=footway", "way/2", {{0, 50}, {100, 50}}, "3'6\""),
                         line("highway=footway", "way/3", {{0, 90}, {100, 90}}, "7.5")},
                        st, inc);
  ASSERT_EQ(fs.size(), 3u);
  EXPECT_NEAR(area(fs[0].area), 1200, 1.0);
  EXPECT_NEAR(area(fs[1].area), 100 * w, 1.0);
  EXPECT_NEAR(area(fs[2].area), 750, 1.0);
  EXPECT_EQ(fs[0].cls, Surface::pedestrian);
  EXPECT_EQ(st.width_tag, 2);
}

TEST(GroundFeatures, ZeroLengthLineIsReportedNotDropped) {
  GroundStats st;
  std::vector<Incomplete> inc;
  auto fs = features_of({line("railway=rail", "way/9", {{5, 5}, {5, 5}})}, st, inc);
  EXPECT_TRUE(fs.empty());
  ASSERT_EQ(inc.size(), 1u);
  EXPECT_EQ(inc[0].id, "way/9");
  EXPECT_EQ(st.invalid.get("line has no length"), 1);
}

TEST(GroundSea, OpenCoastlineClippedByTheExtract) {
  // heading east: land on the left (north), sea on the right (south); both
  // ends stop short of the extent, as a clipped way does
  const Box box = extent(0, 0, 1000, 1000);
  auto sea = make_sea({line("natural=coastline", "way/1", {{100, 500}, {500, 520}, {900, 500}})}, box);
  ASSERT_FALSE(sea.empty());
  EXPECT_TRUE(covers(sea, {500, 250}));
  EXPECT_FALSE(covers(sea, {500, 750}));
  EXPECT_NEAR(area(sea), 1000 * 500 + 400 * 20 / 2.0 * 2, 2000);
  // the same coast the other way round: the sea is north
  auto north = make_sea({line("natural=coastline", "way/1", {{900, 500}, {500, 520}, {100, 500}})}, box);
  EXPECT_TRUE(covers(north, {500, 750}));
  EXPECT_FALSE(covers(north, {500, 250}));
  EXPECT_NEAR(area(sea) + area(north), 1e6, 1.0);
}

TEST(GroundSea, CoastlineTouchingTheExtentItMadeStillGivesTheSea) {
  // the extent is made from the lines, so the coast's lowest point lies on its south
  // side (Monaco's did): the ring closed along that side must not touch itself there
  const std::vector<Line> coast{line("natural=coastline", "way/1", {{0, 50}, {50, 0}, {100, 50}, {100, 60}})};
  Box box;
  for (const auto& v : coast[0].points) box.add(Vec3{v.x, v.y, 0});
  box.add(Vec3{0, 100, 0});
  auto sea = make_sea(coast, box);
  ASSERT_FALSE(sea.empty());
  EXPECT_NEAR(area(sea), 2 * 50 * 50 / 2.0, 1e-6);  // the two triangles under the V
  EXPECT_TRUE(covers(sea, {10, 10}));
  EXPECT_TRUE(covers(sea, {90, 10}));
  EXPECT_FALSE(covers(sea, {50, 60}));
}

TEST(GroundSea, TheSeaCutsTheGround) {
  // 11 × 11 nodes 10 m apart, 5 m high, one below sea level; the sea east of x = 52
  Ground g;
  g.x0 = 0, g.y0 = 0, g.spacing = 10, g.nx = 11, g.ny = 11;
  g.heights.assign(121, 5.0f);
  g.measured.assign(121, 1);
  g.heights[5 * 11 + 9] = -2.0f;
  const std::vector<Polygon> sea{{{{52, -5}, {105, -5}, {105, 105}, {52, 105}}, {}}};
  long under = 0;
  for (int j = 0; j < 11; ++j)
    for (int i = 0; i < 11; ++i) under += (i * 10 > 52 && g.heights[j * 11 + i] > 0);
  EXPECT_EQ(cut_sea(g, sea), under);
  for (int j = 0; j < 11; ++j)
    for (int i = 0; i < 11; ++i) {
      const float z = g.heights[j * 11 + i];
      if (i == 9 && j == 5) EXPECT_EQ(z, -2.0f);  // already below: kept
      else EXPECT_EQ(z, i * 10 > 52 ? 0.0f : 5.0f) << i << "," << j;
    }
  EXPECT_EQ(cut_sea(g, sea), 0);  // nothing left above the sea
  Ground plane;
  EXPECT_EQ(cut_sea(plane, sea), 0);
}

TEST(GroundSea, CoastlineInPiecesIsJoined) {
  const Box box = extent(0, 0, 1000, 1000);
  auto whole = make_sea({line("natural=coastline", "way/1", {{0, 300}, {400, 350}, {1000, 300}})}, box);
  auto pieces = make_sea({line("natural=coastline", "way/2", {{400, 350}, {1000, 300}}),
                          line("natural=coastline", "way/1", {{0, 300}, {400, 350}})},
                         box);
  EXPECT_NEAR(area(whole), area(pieces), 1e-6);
  EXPECT_TRUE(covers(pieces, {500, 100}));
}

TEST(GroundSea, CornerCoastAndIslands) {
  // a coast cutting the south-east corner, heading north-east (land on the left: the
  // sea is in the corner), an island (counter-clockwise) in the sea
  const Box box = extent(0, 0, 1000, 1000);
  auto sea = make_sea({line("natural=coastline", "way/1", {{400, 0}, {1000, 600}}),
                       line("natural=coastline", "way/2", {{800, 100}, {900, 100}, {900, 200}, {800, 200}, {800, 100}})},
                      box);
  EXPECT_TRUE(covers(sea, {950, 50}));
  EXPECT_FALSE(covers(sea, {100, 900}));
  EXPECT_FALSE(covers(sea, {850, 150}));  // the island
  EXPECT_NEAR(area(sea), 600 * 600 / 2.0 - 100 * 100, 1.0);
  // islands alone: the water is all around them
  auto around = make_sea({line("natural=coastline", "way/2", {{800, 100}, {900, 100}, {900, 200}, {800, 200}, {800, 100}})}, box);
  EXPECT_NEAR(area(around), 1e6 - 1e4, 1.0);
  EXPECT_TRUE(make_sea({}, box).empty());
}

TEST(GroundTile, WaterInsideAParkCutsThePark) {
  std::vector<GroundFeature> fs = {square("way/1", Surface::green, 0, 0, 200, 200),
                                   square("way/2", Surface::water, 50, 50, 100, 100)};
  BuiltTile t = tile_of(fs, 0, 0, 200);
  ASSERT_EQ(t.content.features.size(), 2u);
  // water ranks above green: it is written first and keeps its whole area
  EXPECT_EQ(t.content.features[0].source_id, "way/2");
  EXPECT_EQ(t.content.features[0].building, "ground:water");
  EXPECT_EQ(t.content.features[1].source_id, "way/1");
  const auto a = row_areas(t.content);
  EXPECT_NEAR(a[0], 2500, 1e-2);
  EXPECT_NEAR(a[1], 40000 - 2500, 1e-2);
  for (std::size_t v = 0; v < t.content.mesh.vertex_count(); ++v) {
    EXPECT_FLOAT_EQ(t.content.mesh.positions[3 * v + 1], static_cast<float>(GroundOptions{}.lift));
    EXPECT_EQ(t.content.mesh.surfaces[v], uint8_t(t.content.mesh.feature_ids[v] == 0 ? Surface::water : Surface::green));
  }
  // encoded and read back: the class survives Draco as the surface tag, the id as the row
  auto glb = write_glb(t.content, EncodeOptions{});
  ASSERT_TRUE(glb.ok()) << glb.errors.at(0);
  auto back = read_glb_bytes(*glb.value);
  ASSERT_TRUE(back.ok()) << back.errors.at(0);
  const DecodedPrimitive& p = back.value->primitives.at(0);
  ASSERT_EQ(p.surfaces.size(), p.feature_ids.size());
  for (std::size_t v = 0; v < p.surfaces.size(); ++v)
    EXPECT_EQ(p.surfaces[v], uint8_t(p.feature_ids[v] == 0 ? Surface::water : Surface::green));
  EXPECT_EQ(back.value->properties["properties"]["source_id"], nlohmann::json({"way/2", "way/1"}));
  EXPECT_EQ(back.value->gltf["meshes"][0]["primitives"][0]["extensions"]["EXT_mesh_features"]["featureIds"][1]["featureCount"],
            kSurfaceCount);
}

TEST(GroundTile, OverlappingAreasCoverEachPointOnce) {
  // two overlapping parks, a wood over both, a street across: the rows' areas add up to the union
  std::vector<GroundFeature> fs = {square("way/10", Surface::green, 0, 0, 120, 100),
                                   square("way/11", Surface::green, 80, 20, 200, 120),
                                   square("way/12", Surface::wood, 60, 40, 140, 160),
                                   square("way/13", Surface::street, 0, 70, 200, 76)};
  BuiltTile t = tile_of(fs, 0, 0, 200);
  const auto a = row_areas(t.content);
  double sum = 0;
  for (double x : a) sum += x;
  // union: parks 12000 + 12000 - 40*80, wood adds its part outside them, the street adds what it covers outside
  const double parks = 12000 + 12000 - 40 * 80;
  // wood 60..140 x 40..160 outside the parks: y 120..160 (80 x 40) + x 120..140? inside park 2 for y 20..120; x 60..80, y 100..120 outside
  const double wood_out = 80 * 40 + 20 * 20;
  const double street_out = 0;  // 0..200 x 70..76 lies in park 1 (x < 120) and park 2 (x >= 80)
  EXPECT_NEAR(sum, parks + wood_out + street_out, 1e-2);
  // priority: the street keeps its whole area
  ASSERT_EQ(t.content.features[0].source_id, "way/13");
  EXPECT_NEAR(a[0], 200 * 6, 1e-2);
}

TEST(GroundTile, InputOrderNeverShows) {
  std::vector<GroundFeature> fs = {square("way/1", Surface::green, 0, 0, 120, 100), square("way/2", Surface::green, 60, 20, 200, 120),
                                   square("way/3", Surface::water, 30, 30, 90, 90), square("way/4", Surface::street, 0, 50, 200, 58)};
  const auto a = write_glb(tile_of(fs, 0, 0, 200).content, EncodeOptions{});
  std::mt19937 rng(7);
  for (int k = 0; k < 3; ++k) {
    std::shuffle(fs.begin(), fs.end(), rng);
    const auto b = write_glb(tile_of(fs, 0, 0, 200).content, EncodeOptions{});
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(*a.value, *b.value);
  }
}

TEST(GroundTile, NoEdgeAlongTheClip) {
  // a park across the tile's east border: its outline inside is drawn, the cut is not
  std::vector<GroundFeature> fs = {square("way/1", Surface::green, 50, 50, 300, 150)};
  BuiltTile t = tile_of(fs, 0, 0, 200);
  const auto& e = t.content.edges.lines;
  ASSERT_FALSE(e.empty());
  const auto& p = t.content.mesh.positions;
  for (std::size_t i = 0; i + 1 < e.size(); i += 2) {
    const bool east = std::abs(p[3 * e[i]] - 100) < 1e-3 && std::abs(p[3 * e[i + 1]] - 100) < 1e-3;
    EXPECT_FALSE(east) << "edge along the clipped border";
  }
  EXPECT_EQ(e.size() / 2, 3u);  // west, north, south sides of the park
}

TEST(GroundTile, GridLeavesOutEmptySquares) {
  std::vector<GroundFeature> fs = {square("way/1", Surface::green, 10, 10, 90, 90), square("way/2", Surface::water, 910, 910, 990, 990)};
  auto grid = ground_grid(fs, extent(0, 0, 1000, 1000), 500);
  ASSERT_EQ(grid.size(), 2u);
  EXPECT_EQ(grid[0].x, 0);
  EXPECT_EQ(grid[1].x, 1);
  EXPECT_EQ(grid[1].y, 1);
  EXPECT_EQ(ground_tile_uri(grid[1]), "tiles/ground/1/1.glb");
}

TEST(GroundTile, SquareInsideOneFeatureHasNoEdgesAndStillEncodes) {
  // open sea all around the square: every border is the clip's, so there is no outline
  std::vector<GroundFeature> fs = {square("coastline", Surface::water, -100, -100, 300, 300)};
  BuiltTile t = tile_of(fs, 0, 0, 200);
  EXPECT_TRUE(t.content.edges.lines.empty());
  auto glb = write_glb(t.content, EncodeOptions{});
  ASSERT_TRUE(glb.ok()) << glb.errors.at(0);
  auto back = read_glb_bytes(*glb.value);
  ASSERT_TRUE(back.ok()) << back.errors.at(0);
  const auto& prim = back.value->gltf["meshes"][0]["primitives"][0];
  EXPECT_FALSE(prim["extensions"].contains("CESIUM_primitive_outline"));
  EXPECT_FALSE(prim["extensions"].contains("MERIAN_npr_edges"));
  for (const auto& v : back.value->gltf["bufferViews"]) EXPECT_GT(v["byteLength"].get<int>(), 0);
  EXPECT_NEAR(row_areas(t.content).at(0), 200.0 * 200.0, 1e-2);
}

TEST(GroundRead, OsmFixtureGivesLinesAreasTreesAndReasons) {
  auto r = read_osm(std::string(MERIAN_TEST_DATA) + "/tiler/ground_features.osm");
  ASSERT_TRUE(r.ok()) << r.errors.at(0);
  const SourceData& d = *r.value;
  auto line = [&](const std::string& id) -> const SourceLine* {
    for (const auto& l : d.lines)
      if (l.source_id == id) return &l;
    return nullptr;
  };
  ASSERT_NE(line("way/200"), nullptr);
  EXPECT_TRUE(line("way/200")->width.empty());
  EXPECT_TRUE(line("way/200")->cell_border);
  ASSERT_NE(line("way/202"), nullptr);  // a footway: ground only, not a cell border
  EXPECT_FALSE(line("way/202")->cell_border);
  EXPECT_EQ(line("way/202")->width, "6'");
  EXPECT_EQ(line("way/204"), nullptr);  // a tunnel
  ASSERT_NE(line("way/400"), nullptr);
  EXPECT_EQ(line("way/400")->kind, "natural=coastline");
  std::map<std::string, const SourceArea*> areas;
  for (const auto& a : d.areas) areas[a.source_id] = &a;
  ASSERT_EQ(areas.size(), 5u);
  EXPECT_EQ(areas.at("way/300")->cls, "green");
  EXPECT_EQ(areas.at("way/301")->cls, "water");
  EXPECT_EQ(areas.at("way/302")->cls, "wood");
  EXPECT_EQ(areas.at("relation/500")->cls, "green");
  EXPECT_EQ(areas.at("relation/500")->inners.size(), 1u);
  ASSERT_EQ(d.ground_incomplete.size(), 1u);
  EXPECT_EQ(d.ground_incomplete[0].id, "way/304");
  EXPECT_EQ(d.ground_incomplete[0].reason, "area way is not closed");
  EXPECT_EQ(d.trees.size(), 5u);  // two natural=tree nodes, a tree row of three
  EXPECT_EQ(d.buildings.size(), 2u);
  EXPECT_TRUE(d.incomplete.empty());
}
