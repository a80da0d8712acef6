// Stages 1-8 of pipeline.h (read ... party walls, partition) over all inputs,
// timed: what every tile is built from.
#include <algorithm>
#include <chrono>
#include <iterator>

#include "merian/tiler.h"

namespace merian {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

}  // namespace

Result<Prepared> prepare(const TilerOptions& opt) {
  Prepared p;
  const auto t_start = Clock::now();
  SourceData& src = p.source;
  for (const auto& path : opt.inputs) {
    auto r = read_input(path);
    if (!r.ok()) return Result<Prepared>::failure(r.errors.empty() ? path + ": read failed" : r.errors.front());
    auto& d = *r.value;
    std::move(d.buildings.begin(), d.buildings.end(), std::back_inserter(src.buildings));
    std::move(d.incomplete.begin(), d.incomplete.end(), std::back_inserter(src.incomplete));
    src.inputs.insert(src.inputs.end(), d.inputs.begin(), d.inputs.end());
  }
  std::stable_sort(src.buildings.begin(), src.buildings.end(),
                   [](const SourceBuilding& a, const SourceBuilding& b) { return a.source_id < b.source_id; });
  p.read_ms = ms_since(t_start);

  auto t = Clock::now();
  p.frame = make_frame(src);
  p.buildings.reserve(src.buildings.size());
  for (const auto& sb : src.buildings) p.buildings.push_back(build_building(sb, p.frame, opt.repair, opt.heights, p.invalid_tags));
  p.source_buildings = src.buildings.size();
  std::vector<SourceBuilding>().swap(src.buildings);
  p.parts = std::count_if(p.buildings.begin(), p.buildings.end(), [](const Building& b) { return b.is_part; });
  p.represented_by_parts = apply_building_parts(p.buildings);
  for (const auto& path : opt.landmarks) {
    auto lms = read_landmarks(path, p.frame);
    if (!lms.ok()) return Result<Prepared>::failure(lms.errors.front());
    const LandmarkStats st = apply_landmarks(std::move(*lms.value), p.buildings);
    p.landmarks.placed += st.placed, p.landmarks.by_id += st.by_id, p.landmarks.by_overlap += st.by_overlap;
    p.landmarks.added += st.added, p.landmarks.replaced += st.replaced;
    p.source_buildings += st.added;  // a landmark of its own is an input building object too
    src.inputs.push_back(path);
  }
  // after parts and landmarks: the footprints that will be built
  if (opt.roofs.lod2) p.party_wall_buildings = find_party_walls(p.buildings);
  p.repair_ms = ms_since(t);

  t = Clock::now();
  p.root = partition(p.buildings, opt.partition);
  p.partition_ms = ms_since(t);
  return Result<Prepared>::success(std::move(p));
}

}  // namespace merian
