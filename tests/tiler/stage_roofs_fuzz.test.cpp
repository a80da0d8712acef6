// Property test of the LoD2 roof path on thousands of generated footprints
// of the kinds that break straight skeletons (CONTRIBUTING.md "Library
// pitfalls", CGAL 5.5 straight skeletons): every
// building is emitted, as a closed, consistently oriented solid inside its
// footprint's prism and under its height, in bounded time. The skeleton runs
// in the worker pool, as in the tiler. Fallbacks are counted per category and
// printed; a worker that hangs or crashes costs one building its roof, never
// the run.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "../../tiler/src/model/geometry2d.h"
#include "../../tiler/src/model/skeleton_pool.h"
#include "merian/pipeline.h"
#include "test_meshes.h"

using namespace merian;

namespace {

// Small deterministic generator (the same footprints on every machine).
struct Rng {
  uint64_t s;
  double next() {  // [0, 1)
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  }
  double in(double a, double b) { return a + (b - a) * next(); }
};

Ring rect(double w, double d) { return {{0, 0}, {w, 0}, {w, d}, {0, d}}; }

Ring star(Rng& g, int n, double r0, double r1) {
  Ring r;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * (i + g.in(0, 0.6)) / n, rad = g.in(r0, r1);
    r.push_back({rad * std::cos(a), rad * std::sin(a)});
  }
  return r;
}

// One footprint (outers, inners) of a category.
void generate(const std::string& cat, Rng& g, std::vector<Ring>& outers, std::vector<Ring>& inners) {
  outers.clear(), inners.clear();
  if (cat == "near_collinear") {
    const double w = g.in(8, 30), d = g.in(5, 15);
    Ring r;
    const int k = 2 + static_cast<int>(g.in(0, 6));
    for (int i = 0; i < k; ++i) r.push_back({w * i / k, g.in(-1e-2, 1e-2) * (i % 2)});
    r.push_back({w, 0}), r.push_back({w, d});
    for (int i = k - 1; i > 0; --i) r.push_back({w * i / k, d + g.in(-1e-4, 1e-4)});
    r.push_back({0, d});
    outers.push_back(r);
  } else if (cat == "mm_edges") {
    Ring r = star(g, 6 + static_cast<int>(g.in(0, 6)), 6, 12), out;
    for (const auto& p : r) out.push_back(p), out.push_back({p.x + g.in(0.0005, 0.002), p.y + g.in(-0.001, 0.001)});
    outers.push_back(out);
  } else if (cat == "spikes") {
    Ring r;
    const int n = 8 + static_cast<int>(g.in(0, 12));
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      const double rad = (i % 3 == 0) ? g.in(15, 30) : g.in(5, 8);
      r.push_back({rad * std::cos(a), rad * std::sin(a)});
      if (i % 3 == 0) r.push_back({rad * std::cos(a + 0.002), rad * std::sin(a + 0.002)});  // a needle
    }
    outers.push_back(r);
  } else if (cat == "combs") {
    const int teeth = 3 + static_cast<int>(g.in(0, 10));
    const double tw = g.in(0.3, 2.5), gap = g.in(0.3, 3), len = g.in(3, 12), base = g.in(2, 6);
    Ring r{{0, 0}};
    double x = 0;
    for (int t = 0; t < teeth; ++t) {
      r.push_back({x, -len});
      r.push_back({x + tw, -len});
      r.push_back({x + tw, 0});
      x += tw + gap;
      r.push_back({x, 0});
    }
    r.back() = {x - gap, 0};
    r.push_back({x - gap, base});
    r.push_back({0, base});
    outers.push_back(r);
  } else if (cat == "hole_near_shell") {
    const double w = g.in(15, 40), d = g.in(15, 40), c = g.in(0.005, 0.3);
    outers.push_back(rect(w, d));
    const double hw = g.in(2, w / 2), hd = g.in(2, d / 2);
    inners.push_back({{c, c}, {c, c + hd}, {c + hw, c + hd}, {c + hw, c}});
    if (g.next() < 0.5) inners.push_back({{w - c - 3, d - c - 3}, {w - c - 3, d - c}, {w - c, d - c}, {w - c, d - c - 3}});
  } else if (cat == "curves") {
    const int n = 100 + static_cast<int>(g.in(0, 150));
    const double a = g.in(8, 40), b = g.in(5, 30), noise = g.in(0, 0.05);
    Ring r;
    for (int i = 0; i < n; ++i) {
      const double t = 2 * M_PI * i / n;
      r.push_back({a * std::cos(t) + g.in(-noise, noise), b * std::sin(t) + g.in(-noise, noise)});
    }
    outers.push_back(r);
    if (g.next() < 0.3) {
      Ring h;
      for (int i = n / 2; i-- > 0;) h.push_back({0.4 * a * std::cos(4 * M_PI * i / n), 0.4 * b * std::sin(4 * M_PI * i / n)});
      inners.push_back(h);
    }
  } else if (cat == "huge_coordinates") {
    const double ox = g.in(-5e6, 5e6), oy = g.in(-5e6, 5e6);
    Ring r = g.next() < 0.5 ? rect(g.in(6, 30), g.in(5, 20)) : star(g, 5 + static_cast<int>(g.in(0, 8)), 5, 15);
    for (auto& p : r) p.x += ox, p.y += oy;
    outers.push_back(r);
  } else {  // random
    outers.push_back(star(g, 4 + static_cast<int>(g.in(0, 20)), g.in(2, 8), g.in(8, 25)));
  }
}

const char* kCategories[] = {"near_collinear", "mm_edges", "spikes", "combs", "hole_near_shell", "curves", "huge_coordinates", "random"};
const char* kShapes[] = {"hipped", "gabled", "half-hipped", "pyramidal", "skillion", "mansard", "gambrel", "dome", "onion", "round"};

bool inside_prism(const std::vector<Polygon>& fp, const Vec2& q, double tol) {
  for (const auto& p : fp) {
    bool near = false;
    auto ring_near = [&](const Ring& r) {
      for (std::size_t i = 0; i < r.size(); ++i)
        near = near || geo2::point_segment_distance2(q, r[i], r[(i + 1) % r.size()]) <= tol * tol;
    };
    ring_near(p.outer);
    for (const auto& h : p.holes) ring_near(h);
    bool in = geo2::inside(p.outer, q);
    for (const auto& h : p.holes) in = in && !geo2::inside(h, q);
    if (in || near) return true;
  }
  return false;
}

}  // namespace

TEST(RoofsFuzz, EveryGeneratedFootprintGivesAClosedSolidInsideItsPrism) {
  constexpr int kPerCategory = 250;
  RoofOptions opt;  // worker pool, as in the tiler
  Rng g{20261213};
  std::map<std::string, std::map<std::string, int>> fallbacks;  // category → reason → count
  std::map<std::string, int> emitted, lod1, problems;
  double worst_ms = 0;
  int total = 0;
  for (const char* cat : kCategories) {
    for (int i = 0; i < kPerCategory; ++i, ++total) {
      std::vector<Ring> outers, inners;
      generate(cat, g, outers, inners);
      std::vector<std::string> repair_fb;
      Building b;
      b.footprint = repair_footprint(outers, inners, RepairOptions{}, repair_fb);
      if (b.footprint.empty()) continue;  // nothing with area: the tiler emits a row without geometry
      b.height = g.in(4, 40);
      b.min_height = g.next() < 0.2 ? g.in(0, b.height / 2) : 0;
      b.roof.shape = kShapes[i % (sizeof kShapes / sizeof *kShapes)];
      b.roof.height = g.next() < 0.5 ? g.in(0.5, 8) : 0;
      b.roof.direction = g.next() < 0.3 ? g.in(0, 360) : -1;
      for (const auto& p : b.footprint) b.area += geo2::signed_area(p.outer);
      const Vec2 c = geo2::centroid(b.footprint[0].outer);
      const Vec3 origin{c.x, c.y, 0};
      Mesh m;
      RoofOutcome o;
      const auto t0 = std::chrono::steady_clock::now();
      bool ok = build_lod2(b, origin, 0, opt, m, o);
      if (!ok) {
        std::vector<uint32_t> scratch;
        ok = extrude_lod1(b, origin, 0, m, scratch);
        ++lod1[cat];
      }
      worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      for (const auto& f : o.fallbacks) ++fallbacks[cat][f];
      if (!o.detail.empty()) ++fallbacks[cat]["(" + o.detail + ")"];
      if (!ok) {
        ++problems[cat];
        ADD_FAILURE() << cat << " #" << i << ": no geometry";
        continue;
      }
      ++emitted[cat];
      const auto cc = test::check_closed(m.positions, m.feature_ids, m.indices);
      bool good = cc.edges_not_twice == 0 && cc.edges_same_direction == 0 && cc.volume > 0;
      // the simplified-footprint fallback builds on the simplified outline,
      // which may leave the original by up to the simplification tolerance
      const double tol = (o.method == "skeleton_simplified" ? opt.simplify_tolerance : 1e-3) * (1 + std::fabs(c.x) * 1e-6);
      for (std::size_t v = 0; v < m.vertex_count() && good; ++v) {
        const double x = m.positions[3 * v] + origin.x, y = -m.positions[3 * v + 2] + origin.y, z = m.positions[3 * v + 1];
        good = z <= b.height + 1e-3 && z >= b.min_height - 1e-3 && inside_prism(b.footprint, {x, y}, tol);
      }
      if (!good) {
        ++problems[cat];
        ADD_FAILURE() << cat << " #" << i << " (" << b.roof.shape << ", " << o.method << "): not closed or outside its prism: "
                      << cc.edges_not_twice << " open edges, " << cc.edges_same_direction << " flipped, volume " << cc.volume;
      }
    }
  }
  std::printf("roof fuzz: %d footprints, worst %.1f ms per building\n", total, worst_ms);
  for (const char* cat : kCategories) {
    std::printf("  %-17s emitted %3d  lod1 %d  problems %d ", cat, emitted[cat], lod1[cat], problems[cat]);
    for (const auto& [f, n] : fallbacks[cat]) std::printf(" %s=%d", f.c_str(), n);
    std::printf("\n");
    EXPECT_GT(emitted[cat], kPerCategory / 2) << cat;
  }
  // bounded: a hang costs at most two skeleton timeouts (full and simplified footprint)
  EXPECT_LT(worst_ms, 2 * opt.skeleton_timeout_ms + 500);
}

TEST(RoofsFuzz, HangingOrCrashingSkeletonCostsOnlyTheRoof) {
  Building b;
  b.footprint = {{rect(12, 6), {}}};
  b.height = 10, b.roof.height = 4, b.roof.shape = "hipped", b.area = 72;
  for (const char* fault : {"crash", "hang"}) {
    SCOPED_TRACE(fault);
    RoofOptions opt;
    opt.skeleton_fault = fault;
    opt.skeleton_timeout_ms = 200;
    const auto before = skeleton_pool_stats();
    Mesh m;
    RoofOutcome o;
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_TRUE(build_lod2(b, {}, 0, opt, m, o));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(o.method, "flat");
    const std::string why = std::string(fault) == "hang" ? "roof_skeleton_timeout" : "roof_skeleton_crashed";
    EXPECT_NE(std::find(o.fallbacks.begin(), o.fallbacks.end(), why), o.fallbacks.end());
    EXPECT_NE(std::find(o.fallbacks.begin(), o.fallbacks.end(), "roof_flat"), o.fallbacks.end());
    const auto after = skeleton_pool_stats();
    if (std::string(fault) == "hang") {
      EXPECT_EQ(after.timeouts - before.timeouts, 2);  // the footprint and its simplification
      EXPECT_LT(ms, 3 * 200 + 500);
    } else {
      EXPECT_EQ(after.crashes - before.crashes, 2);
    }
    EXPECT_EQ(test::check_closed(m.positions, m.feature_ids, m.indices).edges_not_twice, 0u);
  }
  // and the pool still works afterwards (workers were replaced)
  Mesh m;
  RoofOutcome o;
  ASSERT_TRUE(build_lod2(b, {}, 0, RoofOptions{}, m, o));
  EXPECT_EQ(o.method, "skeleton");
  EXPECT_GT(skeleton_pool_stats().restarts, 0);
}
