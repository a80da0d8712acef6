#include "skeleton_pool.h"

namespace merian {

SkeletonStatus skeleton_call(const Polygon& local, const RoofOptions&, Skeleton& out, std::string& why) {
  return compute_skeleton(local, out, why) ? SkeletonStatus::ok : SkeletonStatus::failed;
}

SkeletonPoolStats skeleton_pool_stats() { return {}; }

}  // namespace merian
