// Roof accuracy against the Den Haag LoD2 model (tiler/src/bench/roof_accuracy.*,
// the numbers behind scripts/bench/roofs.sh): skeleton roofs must beat flat
// roofs on pitched roofs by a clear margin, and force_method must do what it
// says. Skips when the (licensed, not committed) model is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "../../tiler/src/bench/roof_accuracy.h"
#include "denhaag_data.h"

using namespace merian;

TEST(RoofAccuracy, SkeletonBeatsFlatOnDenHaagPitchedRoofs) {
  std::string why;
  const std::string path = test::denhaag_city_json(why);
  if (path.empty()) GTEST_SKIP() << "Den Haag city model not available: " << why;
  bench::AccuracyOptions opt;
  auto data = bench::load_truth(path, opt);
  ASSERT_TRUE(data.ok()) << data.errors.front();
  // 1,653 parts; 51 are under ~1 m² (repaired away or no 0.5 m grid sample)
  EXPECT_GT(data.value->parts.size(), 1550u);
  const auto skeleton = bench::score_method(*data.value, {"skeleton", 0}, opt);
  const auto flat = bench::score_method(*data.value, {"flat", 0}, opt);
  const double s = bench::median_rmse(skeleton, true), f = bench::median_rmse(flat, true);
  // Measured 2026-12-13 (0.5 m grid, 573 non-flat parts), median / p90 RMSE:
  //   before party walls: skeleton 0.885 / 1.72 m (gabled 1.32 / 1.98 m), flat 1.832 / 2.63 m (ratio 0.48);
  //   ridge from party walls (1,498 of 1,602 parts have some): skeleton 0.373 / 1.10 m (ratio 0.20),
  //   gabled (289) 0.052 / 1.12 m.
  // Bounds with headroom: 0.3 × flat and 0.55 m; gabled median below 0.2 m.
  EXPECT_LT(s, 0.3 * f) << "skeleton " << s << " m vs flat " << f << " m";
  EXPECT_LT(s, 0.55);
  std::vector<double> gabled;
  for (const auto& b : skeleton.buildings)
    if (b.ok && b.roof_type == "1030") gabled.push_back(b.rmse);
  ASSERT_GT(gabled.size(), 250u);
  std::nth_element(gabled.begin(), gabled.begin() + gabled.size() / 2, gabled.end());
  EXPECT_LT(gabled[gabled.size() / 2], 0.2) << "gabled roofs: the ridge direction from party walls";
  EXPECT_GT(data.value->party_walls, 1200);
  // flat roofs of the model are flat at the ridge height: no error either way
  EXPECT_LT(bench::median_rmse(flat, false), 0.01);
  for (const auto& b : flat.buildings) EXPECT_EQ(b.method, "flat") << b.id;
  long failed = 0;
  for (const auto& b : skeleton.buildings) failed += !b.ok;
  EXPECT_EQ(failed, 0);
}

TEST(RoofAccuracy, ForcedSimplificationSimplifiesTheFootprint) {
  // a rectangle with a vertex 0.3 m off its north edge: gone at 1 m tolerance, kept at 0.1 m
  Building b;
  b.source_id = "t";
  b.footprint = {{{{0, 0}, {12, 0}, {12, 10}, {6, 10.3}, {0, 10}}, {}}};
  b.height = 10, b.roof.height = 3, b.roof.shape = "hipped", b.area = 100;
  auto vertices = [&](double tol) {
    RoofOptions o;
    o.skeleton_workers = 0;
    o.force_method = "skeleton_simplified";
    o.simplify_tolerance = tol;
    Mesh m;
    RoofOutcome oc;
    EXPECT_TRUE(build_lod2(b, {0, 0, 0}, 0, o, m, oc));
    std::size_t ground = 0;
    for (auto s : m.surfaces) ground += s == uint8_t(Surface::ground);
    return ground;  // the ground cap's vertices
  };
  EXPECT_LT(vertices(1.0), vertices(0.1));
}
