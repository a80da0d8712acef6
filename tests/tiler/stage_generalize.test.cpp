// Generalization stages (src/generalize): cells from the street network,
// per-cell aggregation, the Hausdorff error, the landmark rule — where the
// methods fail: one building, courtyards, a building across a cell border,
// no streets, streets that do not close a cell, a huge cell, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "merian/pipeline.h"
#include "test_meshes.h"

using namespace merian;

namespace {

Building box(const std::string& id, double x0, double y0, double x1, double y1, double h) {
  Building b;
  b.source_id = id;
  b.footprint = {{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}}};
  b.centroid = {(x0 + x1) / 2, (y0 + y1) / 2};
  b.area = (x1 - x0) * (y1 - y0);
  b.height = h;
  return b;
}

Line street(std::vector<Vec2> pts) { return Line{"highway=residential", std::move(pts)}; }

// Streets every 100 m from 0 to 300: a 3 × 3 grid of closed blocks.
std::vector<Line> grid_streets() {
  std::vector<Line> ls;
  for (int k = 0; k <= 3; ++k) {
    ls.push_back(street({{0, 100.0 * k}, {300, 100.0 * k}}));
    ls.push_back(street({{100.0 * k, 0}, {100.0 * k, 300}}));
  }
  return ls;
}

double area(const std::vector<Polygon>& ps) {
  double a = 0;
  for (const auto& p : ps) {
    auto ring = [](const Ring& r) {
      double s = 0;
      for (std::size_t i = 0; i < r.size(); ++i) s += r[i].x * r[(i + 1) % r.size()].y - r[(i + 1) % r.size()].x * r[i].y;
      return s / 2;
    };
    a += ring(p.outer);
    for (const auto& h : p.holes) a += ring(h);  // holes are clockwise: negative
  }
  return a;
}

std::vector<uint32_t> all(const std::vector<Building>& bs) {
  std::vector<uint32_t> v(bs.size());
  for (uint32_t i = 0; i < v.size(); ++i) v[i] = i;
  return v;
}

// One level of `bs` at tolerance `tol` over the cells of grid_streets().
GenLevel level_on_grid(const std::vector<Building>& bs, double tol) {
  return generalize_level(bs, all(bs), locate_cells(grid_streets(), bs), tol);
}

}  // namespace

TEST(Cells, BlocksOfAStreetGridAreCells) {
  std::vector<Building> bs = {box("a", 10, 10, 30, 30, 10), box("b", 60, 60, 80, 80, 10), box("c", 110, 10, 130, 30, 10),
                              box("d", 210, 210, 230, 230, 10)};
  const CellMap cm = locate_cells(grid_streets(), bs);
  EXPECT_EQ(cm.cell_of[0], cm.cell_of[1]);  // same block
  EXPECT_NE(cm.cell_of[0], cm.cell_of[2]);
  EXPECT_NE(cm.cell_of[2], cm.cell_of[3]);
  for (int32_t c : cm.cell_of) EXPECT_GE(c, 0);
  EXPECT_EQ(cm.cells, 3u);
  EXPECT_EQ(cm.outside, 0u);
}

TEST(Cells, BuildingAcrossACellBorderGoesToItsCentroidsCell) {
  // 70 % of it west of the street x = 100
  std::vector<Building> bs = {box("across", 72, 40, 112, 60, 10), box("west", 20, 20, 40, 40, 10), box("east", 150, 20, 170, 40, 10)};
  const CellMap cm = locate_cells(grid_streets(), bs);
  EXPECT_EQ(cm.cell_of[0], cm.cell_of[1]);
  EXPECT_NE(cm.cell_of[0], cm.cell_of[2]);
}

TEST(Cells, NoStreetsAndOpenStreetsFallBackToTheGrid) {
  std::vector<Building> bs = {box("a", 10, 10, 30, 30, 10), box("b", 500, 10, 520, 30, 10)};
  const CellMap none = locate_cells({}, bs);
  EXPECT_EQ(none.cell_of, (std::vector<int32_t>{-1, -1}));
  EXPECT_EQ(none.outside, 2u);
  // a U of streets and a dead end close no cell
  const CellMap open = locate_cells({street({{0, 100}, {0, 0}, {100, 0}, {100, 100}}), street({{40, 0}, {40, 60}})}, bs);
  EXPECT_EQ(open.cell_of, (std::vector<int32_t>{-1, -1}));
  EXPECT_EQ(open.cells, 0u);
  // the fallback: grid squares of the level's size, distinct from every face
  EXPECT_NE(cell_key(none, bs, 0, 100), cell_key(none, bs, 1, 100));
  EXPECT_EQ(cell_key(none, bs, 0, 1000), cell_key(none, bs, 1, 1000));
  EXPECT_LT(cell_key(none, bs, 0, 100), 0);
}

TEST(Cells, DeadEndInsideABlockSplitsNothing) {
  auto ls = grid_streets();
  ls.push_back(street({{150, 0}, {150, 50}}));  // a cul-de-sac into the block south-centre
  std::vector<Building> bs = {box("w", 110, 10, 130, 30, 10), box("e", 170, 10, 190, 30, 10)};
  const CellMap cm = locate_cells(ls, bs);
  EXPECT_GE(cm.cell_of[0], 0);
  EXPECT_EQ(cm.cell_of[0], cm.cell_of[1]);
}

TEST(Cells, HugeCellFallsBackToTheGrid) {
  std::vector<Line> ring = {street({{0, 0}, {1000, 0}, {1000, 1000}, {0, 1000}, {0, 0}})};
  std::vector<Building> bs = {box("a", 10, 10, 30, 30, 10)};
  const CellMap cm = locate_cells(ring, bs, CellOptions{250000});
  EXPECT_EQ(cm.cell_of[0], -1);
  EXPECT_EQ(cm.huge, 1u);
  EXPECT_EQ(locate_cells(ring, bs, CellOptions{2e6}).cell_of[0], 0);
}

TEST(Aggregate, OneBuildingCellIsItsOwnSolid) {
  std::vector<Building> bs = {box("a", 10, 10, 30, 30, 12)};
  const GenLevel g = level_on_grid(bs, 1.0);
  ASSERT_EQ(g.solids.size(), 1u);
  EXPECT_EQ(g.solids[0].members, (std::vector<uint32_t>{0}));
  EXPECT_NEAR(area(g.solids[0].footprint), 400, 1e-3);  // buffer round-off
  EXPECT_DOUBLE_EQ(g.solids[0].height, 12);
  EXPECT_LT(g.error_xy, 0.5);
}

TEST(Aggregate, NeighboursMergeAtTheWeightedHeightAndCellsStayApart) {
  // two buildings 1 m apart in one block, one in the next block
  std::vector<Building> bs = {box("a", 10, 10, 30, 30, 10), box("b", 31, 10, 41, 30, 20), box("c", 110, 10, 130, 30, 10)};
  const GenLevel g = level_on_grid(bs, 2.0);
  ASSERT_EQ(g.solids.size(), 2u);
  EXPECT_EQ(g.solids[0].members, (std::vector<uint32_t>{0, 1}));
  ASSERT_EQ(g.solids[0].footprint.size(), 1u);  // closed into one block
  EXPECT_NEAR(area(g.solids[0].footprint), 620, 25);
  EXPECT_NEAR(g.solids[0].height, (400 * 10 + 200 * 20) / 600.0, 1e-9);
  EXPECT_EQ(g.solids[1].members, (std::vector<uint32_t>{2}));
  EXPECT_EQ(g.merged, 3);
  // heights 10 and 20 at 13.3: the vertical error is measured, not a constant
  EXPECT_NEAR(g.error_z, 20 - 40 / 3.0, 1e-9);
  EXPECT_GT(g.error_xy, 0.4);  // the 1 m gap filled
  EXPECT_LT(g.error_xy, 2.0);
}

TEST(Aggregate, CourtyardStaysWhereItIsLargerThanAPixel) {
  Building court = box("court", 10, 10, 90, 90, 15);
  court.footprint[0].holes = {{{30, 30}, {30, 70}, {70, 70}, {70, 30}}};
  court.area = 6400 - 1600;
  std::vector<Building> bs = {court};
  const GenLevel fine = level_on_grid(bs, 2.0);
  ASSERT_EQ(fine.solids.size(), 1u);
  ASSERT_EQ(fine.solids[0].footprint.size(), 1u);
  EXPECT_EQ(fine.solids[0].footprint[0].holes.size(), 1u);
  EXPECT_NEAR(area(fine.solids[0].footprint), 4800, 30);
  // a 40 m courtyard is below a 50 m pixel: it fills
  const GenLevel coarse = level_on_grid(bs, 50.0);
  ASSERT_EQ(coarse.solids.size(), 1u);
  for (const auto& p : coarse.solids[0].footprint) EXPECT_TRUE(p.holes.empty());
}

// Two houses meeting at one corner: closing and opening keep them touching
// at a point, where four walls would share one vertical edge. The block is
// parted there (1/64 of a pixel) and its prism is a closed shell.
TEST(Aggregate, BlocksTouchingAtAPointArePartedIntoClosedSolids) {
  std::vector<Building> bs = {box("sw", 10, 10, 40, 40, 10), box("ne", 40, 40, 70, 70, 10)};
  const double tol = 1.0;
  const GenLevel g = level_on_grid(bs, tol);
  ASSERT_EQ(g.solids.size(), 1u);
  const auto& fp = g.solids[0].footprint;
  ASSERT_EQ(fp.size(), 2u);
  double nearest = 1e300;
  for (const auto& a : fp[0].outer)
    for (const auto& b : fp[1].outer) nearest = std::min(nearest, std::hypot(a.x - b.x, a.y - b.y));
  EXPECT_GE(nearest, tol / 64);
  EXPECT_LT(nearest, tol / 4);
  // eroded by at most 1/16 of a pixel along its 240 m of outline
  EXPECT_LT(area(fp), 1800);
  EXPECT_GT(area(fp), 1800 - 240 * tol / 16);
  EXPECT_LE(g.error_xy, tol);
  Building b = bs[0];
  b.footprint = fp;
  Mesh m;
  std::vector<uint32_t> scratch;
  ASSERT_TRUE(extrude_lod1(b, Vec3{0, 0, 0}, 0, m, scratch));
  const auto c = test::check_closed(m.positions, m.feature_ids, m.indices);
  EXPECT_EQ(c.edges_not_twice, 0u);
  EXPECT_EQ(c.edges_same_direction, 0u);
  EXPECT_GT(c.volume, 0);
}

// Four 30 m houses 15 m apart in one block (tests/data/tiler/all_landmark_cell.osm,
// as the tiler places them): Boost 1.74's shrinking of the grown block lost
// one to three of them at 7 % of the tolerances near 0.28 m. A closing keeps
// every house; the measured error stays near the pixel.
TEST(Aggregate, ClosingKeepsEveryBuildingOfABlock) {
  const std::vector<std::vector<Vec2>> rings = {
      {{-87.55761530833297, 12.507380868694586}, {-57.53881341255105, 12.506787106587982},
       {-57.538342373495098, 42.533135365865419}, {-87.556898521400754, 42.533729123264351}},
      {{-42.529412462585015, 12.506582357293599}, {-12.510610560206237, 12.506357123355686},
       {-12.510508142734531, 42.532705385814907}, {-42.529064297354317, 42.53293061865655}},
      {{-87.556539994446553, 57.552474462455493}, {-57.538106766010536, 57.55188070774372},
       {-57.537635724984519, 87.578230810574311}, {-87.555823204699877, 87.578824560237621}},
      {{-42.528890149695457, 57.551675961469613}, {-12.510456914697777, 57.551450729594634},
       {-12.510354496719053, 87.577800835751972}, {-42.528541983098677, 87.57802606573847}}};
  std::vector<Building> bs;
  for (const auto& r : rings) {
    Building b = box("house" + std::to_string(bs.size()), 0, 0, 1, 1, 7.5);
    b.footprint = {{r, {}}};
    b.area = 900;
    b.centroid = {(r[0].x + r[2].x) / 2, (r[0].y + r[2].y) / 2};
    bs.push_back(b);
  }
  CellMap one_block;
  one_block.cell_of = {0, 0, 0, 0};
  one_block.cells = 1;
  int lost = 0;
  for (int k = 0; k < 2000; ++k) {
    const double tol = 0.28 + k * 1e-6;
    const GenLevel g = generalize_level(bs, all(bs), one_block, tol);
    ASSERT_EQ(g.solids.size(), 1u);
    lost += g.solids[0].footprint.size() < 4;
    EXPECT_LT(g.error_xy, 3 * tol) << tol;
  }
  EXPECT_EQ(lost, 0);
}

TEST(Aggregate, TowerStaysItsOwnSolid) {
  std::vector<Building> bs = {box("low1", 10, 10, 40, 40, 10), box("low2", 41, 10, 80, 40, 12), box("tower", 50, 60, 60, 70, 80)};
  const GenLevel g = level_on_grid(bs, 1.0);
  ASSERT_EQ(g.solids.size(), 2u);
  EXPECT_EQ(g.solids[0].members, (std::vector<uint32_t>{0, 1}));
  EXPECT_TRUE(g.solids[1].outlier);
  EXPECT_EQ(g.solids[1].members, (std::vector<uint32_t>{2}));
  EXPECT_DOUBLE_EQ(g.solids[1].height, 80);
  EXPECT_EQ(g.outliers, 1);
}

TEST(Aggregate, BuildingSmallerThanAPixelGoesAndIsCounted) {
  std::vector<Building> bs = {box("shed", 10, 10, 12, 12, 3), box("house", 150, 10, 170, 30, 9)};
  const GenLevel g = level_on_grid(bs, 5.0);
  ASSERT_EQ(g.solids.size(), 1u);
  EXPECT_EQ(g.solids[0].members, (std::vector<uint32_t>{1}));
  EXPECT_EQ(g.below_pixel, 1);
  EXPECT_GE(g.error_xy, std::hypot(2.0, 2.0) / 2 - 1e-9);  // the shed's absence is measured
}

TEST(Aggregate, NoStreetsUsesGridCellsOfTheLevel) {
  std::vector<Building> bs;
  for (int i = 0; i < 20; ++i) bs.push_back(box("b" + std::to_string(100 + i), i * 50.0, 0, i * 50.0 + 20, 20, 10));
  const CellMap cm = locate_cells({}, bs);
  const GenLevel fine = generalize_level(bs, all(bs), cm, 1.0);    // 60 m grid
  const GenLevel coarse = generalize_level(bs, all(bs), cm, 20.0);  // 640 m grid
  EXPECT_GT(fine.cells, coarse.cells);
  std::set<uint32_t> seen;
  for (const auto& s : coarse.solids) seen.insert(s.members.begin(), s.members.end());
  EXPECT_EQ(seen.size(), bs.size());
}

TEST(Aggregate, Deterministic) {
  std::vector<Building> bs;
  for (int i = 0; i < 60; ++i) {
    const double x = (i % 10) * 29.0 + 3, y = (i / 10) * 47.0 + 4;
    bs.push_back(box("b" + std::to_string(i), x, y, x + 17 + i % 5, y + 13 + i % 7, 6 + i % 9));
  }
  const GenLevel a = level_on_grid(bs, 3.0), b = level_on_grid(bs, 3.0);
  ASSERT_EQ(a.solids.size(), b.solids.size());
  for (std::size_t k = 0; k < a.solids.size(); ++k) {
    EXPECT_EQ(a.solids[k].members, b.solids[k].members);
    ASSERT_EQ(a.solids[k].footprint.size(), b.solids[k].footprint.size());
    for (std::size_t p = 0; p < a.solids[k].footprint.size(); ++p)
      for (std::size_t v = 0; v < a.solids[k].footprint[p].outer.size(); ++v) {
        EXPECT_EQ(a.solids[k].footprint[p].outer[v].x, b.solids[k].footprint[p].outer[v].x);
        EXPECT_EQ(a.solids[k].footprint[p].outer[v].y, b.solids[k].footprint[p].outer[v].y);
      }
  }
  EXPECT_EQ(a.error_xy, b.error_xy);
}

TEST(GeometricError, HausdorffOfShiftedSquares) {
  const auto a = box("a", 0, 0, 10, 10, 1).footprint, b = box("b", 3, 0, 13, 10, 1).footprint;
  EXPECT_NEAR(hausdorff_distance(a, b, 0.5), 3, 1e-9);
  EXPECT_NEAR(hausdorff_distance(a, a, 0.5), 0, 1e-12);
  // a point of a far from b's vertices but inside b counts 0; one 5 m beyond counts 5
  const auto wide = box("w", 0, 0, 10, 10, 1).footprint, tall = box("t", 0, 0, 10, 15, 1).footprint;
  EXPECT_NEAR(hausdorff_distance(wide, tall, 0.5), 5, 1e-9);
}

TEST(LandmarkRule, DefaultRuleParsesAndMatches) {
  auto r = parse_landmark_rule(default_landmark_rule_json());
  ASSERT_TRUE(r.ok()) << r.errors.front();
  Tags church{{{"building", "church"}}}, house{{{"building", "house"}}}, hist{{{"building", "yes"}, {"historic", "castle"}}},
      wd_no{{{"building", "yes"}, {"wikidata", "no"}}}, wd{{{"building", "apartments"}, {"wikidata", "Q1"}}},
      wd_church{{{"building", "yes"}, {"amenity", "place_of_worship"}, {"wikidata", "Q2"}}};
  EXPECT_EQ(landmark_reason(church, 20, *r.value), "tag:building");
  EXPECT_EQ(landmark_reason(hist, 8, *r.value), "tag:historic");
  EXPECT_EQ(landmark_reason(house, 8, *r.value), "");
  EXPECT_EQ(landmark_reason(wd_no, 8, *r.value), "");
  // notability alone (a wikidata item) is no landmark; a landmark class is
  EXPECT_EQ(landmark_reason(wd, 20, *r.value), "");
  EXPECT_EQ(landmark_reason(wd_church, 20, *r.value), "tag:amenity");
  EXPECT_EQ(landmark_reason(house, 120, *r.value), "height");
}

TEST(LandmarkRule, BadRulesSayWhy) {
  EXPECT_NE(parse_landmark_rule("[").errors.front().find("not JSON"), std::string::npos);
  EXPECT_NE(parse_landmark_rule(R"({"any_of": [{"values": []}]})").errors.front().find("any_of[0]"), std::string::npos);
  EXPECT_NE(parse_landmark_rule(R"({"min_height": -3})").errors.front().find("min_height"), std::string::npos);
  EXPECT_NE(parse_landmark_rule(R"({"colour": 1})").errors.front().find("colour"), std::string::npos);
}

TEST(LandmarkRule, PartsOfALandmarkJoinIt) {
  std::vector<Building> bs = {box("outline", 0, 0, 40, 40, 30), box("part_in", 5, 5, 20, 20, 30), box("part_out", 50, 5, 60, 20, 9)};
  bs[0].landmark_tier = "tag:building";
  bs[1].is_part = bs[2].is_part = true;
  EXPECT_EQ(mark_landmark_parts(bs), 1);
  EXPECT_EQ(bs[1].landmark_tier, "part_of_landmark");
  EXPECT_EQ(bs[2].landmark_tier, "");
}
