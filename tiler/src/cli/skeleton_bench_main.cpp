// merian-skeleton-bench [-o OUT.json]
// What the straight skeleton's work bounds (skeleton.h) cost: CGAL in-process
// on seeded star polygons (every other vertex reflex, the worst case of
// CGAL's O(reflex × vertices) split-event search) of growing size, each
// side of the bounds. Prints one line per polygon; JSON to OUT.json
// (default build/bench/skeleton_bounds.json). The wall-clock guard of
// skeleton_pool.h (--skeleton-timeout-ms) must stay far above the slowest
// time under the bounds, so that only a genuine hang ever reaches it.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "../model/skeleton.h"
#include "merian/exit_codes.h"

using namespace merian;

namespace {

// n vertices on radii alternating 50 m and 50·(0.7 ± 0.1) m: n/2 reflex.
Polygon star(std::size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  Polygon p;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * M_PI * static_cast<double>(i) / static_cast<double>(n);
    const double r = i % 2 ? 50 * (0.7 + jitter(rng)) : 50;
    p.outer.push_back({std::round(r * std::cos(a) * 1e6) / 1e6, std::round(r * std::sin(a) * 1e6) / 1e6});
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  std::string output = "build/bench/skeleton_bounds.json";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-o" && i + 1 < argc) output = argv[++i];
    else { std::fprintf(stderr, "usage: merian-skeleton-bench [-o OUT.json]\n"); return kExitArgs; }
  }
  nlohmann::json rows = nlohmann::json::array();
  double slowest_inside = 0;
  for (std::size_t n : {50, 100, 200, 300, 400, 500, 2000, 4000, 8000}) {
    const Polygon p = star(n, static_cast<uint32_t>(n));
    const SkeletonWork w = skeleton_work(p);
    Skeleton sk;
    std::string why;
    const auto t0 = std::chrono::steady_clock::now();
    long events = 0;
    const SkeletonStatus st = compute_skeleton(p, sk, why, &events);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const char* name = st == SkeletonStatus::ok ? "ok" : st == SkeletonStatus::bounded ? "bounded" : "failed";
    if (st != SkeletonStatus::bounded) slowest_inside = std::max(slowest_inside, ms);
    std::printf("star %6zu vertices %6zu reflex: %-7s %8ld events %9.1f ms  %s\n", w.vertices, w.reflex, name, events, ms,
                why.c_str());
    rows.push_back({{"vertices", w.vertices}, {"reflex", w.reflex}, {"status", name}, {"events", events}, {"ms", ms}, {"why", why}});
  }
  std::printf("slowest call under the bounds: %.1f ms\n", slowest_inside);
  const nlohmann::json out = {{"bounds",
                               {{"max_vertices", kSkeletonMaxVertices},
                                {"max_split_tests", kSkeletonMaxSplitTests},
                                {"max_events", kSkeletonMaxEvents}}},
                              {"polygons", rows},
                              {"slowest_under_bounds_ms", slowest_inside}};
  std::filesystem::create_directories(std::filesystem::path(output).parent_path());
  std::ofstream(output) << out.dump(2) << "\n";
  return kExitOk;
}
