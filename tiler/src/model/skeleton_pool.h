// Runs compute_skeleton (skeleton.h) where a hang or a crash of CGAL cannot
// take the tiler with it: a small pool of forked worker processes fed through
// pipes, one request at a time per worker, with a time bound per call; a
// worker that dies or overruns is killed and replaced. With
// RoofOptions::skeleton_workers = 0 CGAL runs in-process (tests, benchmarks).
#pragma once
#include <string>

#include "merian/pipeline.h"
#include "skeleton.h"

namespace merian {

SkeletonStatus skeleton_call(const Polygon& local, const RoofOptions& opt, Skeleton& out, std::string& why);

// Counters of the pool since the process started (for tests and the report).
struct SkeletonPoolStats {
  long calls = 0, timeouts = 0, crashes = 0, restarts = 0;
};
SkeletonPoolStats skeleton_pool_stats();

}  // namespace merian
