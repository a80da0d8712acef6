// Stages 1-8 of pipeline.h (read ... party walls, partition) over all inputs,
// timed: what every tile is built from.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "manifest.h"
#include "merian/tiler.h"

namespace merian {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The landmark rule of the run: --landmark-rules FILE, else the compiled-in config/landmarks.json.
Result<LandmarkRule> landmark_rule(const GeneralizeOptions& opt) {
  if (opt.landmark_rules.empty()) return parse_landmark_rule(default_landmark_rule_json());
  std::ifstream in(opt.landmark_rules, std::ios::binary);
  if (!in) return Result<LandmarkRule>::failure(opt.landmark_rules + ": cannot open the landmark rule");
  std::stringstream text;
  text << in.rdbuf();
  auto r = parse_landmark_rule(text.str());
  if (!r.ok()) return Result<LandmarkRule>::failure(opt.landmark_rules + ": " + r.errors.front());
  return r;
}

// --shard: keeps the buildings whose centroid lies in the share's cells, in
// order; the counts of the report are recounted over them, so that the
// shards' reports sum to the whole input's. The model stages before ran over
// the whole input, so a building is the same in its shard as in one run
// (party walls see their neighbours across a cell border).
void keep_share(Prepared& p, const ShardOptions& shard, const std::vector<Counters>& tags_of) {
  std::vector<Building> kept;
  std::set<ShardCell> cells;
  for (std::size_t i = 0; i < p.buildings.size(); ++i) {
    const ShardCell c = shard_cell_of(p.frame, p.buildings[i].centroid);
    if (shard_of(c, shard.count) != shard.index) continue;
    if (!p.buildings[i].footprint.empty()) cells.insert(c);
    for (const auto& [k, n] : tags_of[i].items) p.invalid_tags.add(k, n);
    kept.push_back(std::move(p.buildings[i]));
  }
  p.buildings = std::move(kept);
  p.shard_cells = cells.size();
  p.source_buildings = p.buildings.size();
  p.parts = std::count_if(p.buildings.begin(), p.buildings.end(), [](const Building& b) { return b.is_part; });
  p.represented_by_parts = std::count_if(p.buildings.begin(), p.buildings.end(), [](const Building& b) {
    return std::find(b.fallbacks.begin(), b.fallbacks.end(), "represented_by_parts") != b.fallbacks.end();
  });
  p.party_wall_buildings = std::count_if(p.buildings.begin(), p.buildings.end(), [](const Building& b) {
    return b.roof.party_ridge.x != 0 || b.roof.party_ridge.y != 0;
  });
  p.landmark_tier = std::count_if(p.buildings.begin(), p.buildings.end(),
                                  [](const Building& b) { return !b.landmark_tier.empty() && !b.footprint.empty(); });
  // objects the readers could not build belong to no cell: share 0 reports them
  if (shard.index != 0) p.source.incomplete.clear();
}

// The nodes above the grid's cells (their URIs name the share; those below are global).
void name_share(TileNode& n, const std::string& share) {
  if (n.level >= kShardLevel) return;
  n.share = share;
  for (auto& k : n.children) name_share(k, share);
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
    std::move(d.lines.begin(), d.lines.end(), std::back_inserter(src.lines));
    std::move(d.areas.begin(), d.areas.end(), std::back_inserter(src.areas));
    std::move(d.trees.begin(), d.trees.end(), std::back_inserter(src.trees));
    std::move(d.ground_incomplete.begin(), d.ground_incomplete.end(), std::back_inserter(src.ground_incomplete));
    std::move(d.tree_incomplete.begin(), d.tree_incomplete.end(), std::back_inserter(src.tree_incomplete));
    src.inputs.insert(src.inputs.end(), d.inputs.begin(), d.inputs.end());
  }
  std::stable_sort(src.buildings.begin(), src.buildings.end(),
                   [](const SourceBuilding& a, const SourceBuilding& b) { return a.source_id < b.source_id; });
  p.read_ms = ms_since(t_start);
  // the share's objects are hashed before the model stages consume them
  const std::string share_objects = opt.shard.enabled() ? share_objects_digest(src, opt) : "";

  auto t = Clock::now();
  p.frame = make_frame(src);
  p.buildings.reserve(src.buildings.size());
  LandmarkRule rule;
  if (opt.generalize.enabled) {
    auto r = landmark_rule(opt.generalize);
    if (!r.ok()) return Result<Prepared>::failure(r.errors.front());
    rule = std::move(*r.value);
  }
  // --shard counts a building's invalid tags only in its own share
  std::vector<Counters> tags_of(opt.shard.enabled() ? src.buildings.size() : 0);
  for (const auto& sb : src.buildings) {
    Counters& tags = opt.shard.enabled() ? tags_of[p.buildings.size()] : p.invalid_tags;
    p.buildings.push_back(build_building(sb, p.frame, opt.repair, opt.heights, tags));
    // the landmark rule reads tags, which only the source object still has
    if (opt.generalize.enabled) p.buildings.back().landmark_tier = landmark_reason(sb.tags, p.buildings.back().height, rule);
  }
  p.source_buildings = src.buildings.size();
  std::vector<SourceBuilding>().swap(src.buildings);
  p.repair_ms = ms_since(t);

  // 4b: the ground under the buildings' extent (the plane without --dem)
  t = Clock::now();
  if (!opt.dem.files.empty()) {
    Box extent;
    for (const auto& b : p.buildings)
      for (const auto& poly : b.footprint)
        for (const auto& v : poly.outer) extent.add(Vec3{v.x, v.y, 0});
    if (extent.empty()) extent.add(Vec3{0, 0, 0});
    auto g = read_dem(opt.dem, p.frame, extent);
    if (!g.ok()) return Result<Prepared>::failure(g.errors.front());
    p.ground = std::move(*g.value);
    p.warnings.insert(p.warnings.end(), g.warnings.begin(), g.warnings.end());
    src.inputs.insert(src.inputs.end(), opt.dem.files.begin(), opt.dem.files.end());
  }
  p.ground_ms = ms_since(t);
  t = Clock::now();
  if (opt.generalize.enabled || opt.ground.enabled) {
    std::vector<Line> all = project_lines(p.frame, src.lines);
    // cells are bounded by the street network alone; the ground draws every line
    if (opt.generalize.enabled)
      std::copy_if(all.begin(), all.end(), std::back_inserter(p.lines), [](const Line& l) { return l.cell_border; });
    if (opt.ground.enabled) p.ground_lines = std::move(all);
  }
  if (opt.generalize.enabled) mark_landmark_parts(p.buildings);  // before the parts take the outlines' geometry
  std::vector<SourceLine>().swap(src.lines);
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
  if (opt.generalize.enabled) {
    for (auto& b : p.buildings)
      if (!b.landmark.empty()) b.landmark_tier = "cityjson";
    p.landmark_tier = std::count_if(p.buildings.begin(), p.buildings.end(),
                                    [](const Building& b) { return !b.landmark_tier.empty() && !b.footprint.empty(); });
  }
  // the sea cuts the ground before anything stands on it: the sea of the ground
  // stage (run.cpp: the same extent, every footprint and line)
  if (!p.ground.flat() && !p.ground_lines.empty()) {
    Box extent;
    for (const auto& b : p.buildings)
      for (const auto& poly : b.footprint)
        for (const auto& v : poly.outer) extent.add(Vec3{v.x, v.y, 0});
    for (const auto& l : p.ground_lines)
      for (const auto& v : l.points) extent.add(Vec3{v.x, v.y, 0});
    p.sea_nodes_lowered = cut_sea(p.ground, make_sea(p.ground_lines, extent));
  }
  // after parts and landmarks: the footprints that will be built stand on
  // the lowest ground under them (docs/tile-format.md "Ground")
  if (!p.ground.flat())
    for (auto& b : p.buildings) {
      if (b.footprint.empty()) continue;
      const GroundRange r = ground_range(p.ground, b.footprint);
      b.base = r.lo;
      if (!r.measured) b.fallbacks.push_back("ground_without_dem_data");
    }
  if (opt.roofs.lod2) p.party_wall_buildings = find_party_walls(p.buildings);
  for (const auto& b : p.buildings)
    for (const auto& poly : b.footprint)
      for (const auto& v : poly.outer) p.extent.add(Vec3{v.x, v.y, 0});
  p.repair_ms += ms_since(t);
  // the trees of the whole input, kept out of every building's footprint (of
  // every share: --shard runs keep only theirs next)
  t = Clock::now();
  if (opt.trees.enabled) p.trees = plant_trees(p.source, p.frame, p.ground, p.buildings, opt.trees, p.tree_stats);
  p.trees_ms = ms_since(t);
  t = Clock::now();
  if (opt.shard.enabled()) {
    keep_share(p, opt.shard, tags_of);
    p.share_digest = share_digest(share_objects, opt, p);
  }
  p.repair_ms += ms_since(t);

  t = Clock::now();
  p.root = opt.shard.enabled() ? partition_anchored(p.buildings, p.frame, opt.partition, p.orphans)
                               : partition(p.buildings, opt.partition);
  if (opt.shard.enabled()) name_share(p.root, "shard-" + std::to_string(opt.shard.index) + "-of-" + std::to_string(opt.shard.count));
  p.partition_ms = ms_since(t);
  return Result<Prepared>::success(std::move(p));
}

}  // namespace merian
