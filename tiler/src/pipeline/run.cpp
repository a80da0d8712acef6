// One tiler run: the stages of pipeline.h chained in order, timed, counted,
// and written atomically (output_dir.h). Leaves are built and encoded on a
// small thread pool; results are written in leaf order, so the output does
// not depend on scheduling.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <mutex>
#include <thread>

#include "manifest.h"
#include "merian/tiler.h"
#include "output_dir.h"
#include "output_guard.h"

namespace merian {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// A leaf after stages 9 and 10: its encoded bytes (or why not) and what the
// tileset and the report need; the mesh itself is dropped once encoded.
struct LeafOut {
  std::vector<uint8_t> glb;
  std::string error;
  double encode_ms = 0;
  Box bounds;
  Vec3 centre;
  Mat4 frame{};       // tile frame → ECEF
  Box frame_bounds;   // the content in its own frame
  double max_height = 0;
  std::vector<std::pair<uint32_t, std::string>> extra_fallbacks;  // building, reason
  TileStats stats;
  double geometric_error = 0;
  GenLevel level;  // inner tiles: counts only
};

std::string uri_of(const TileNode& n) { return tile_uri(n); }
std::string uri_of(const GroundTile& t) { return ground_tile_uri(t); }
std::size_t size_of(const TileNode& n) { return n.buildings.size(); }
std::size_t size_of(const GroundTile& t) { return t.features.size(); }
// buildings a finished tile adds to the progress: a leaf's own
std::size_t buildings_of(const TileNode& n) { return n.leaf() ? n.buildings.size() : 0; }
std::size_t buildings_of(const GroundTile&) { return 0; }

// A tile's content into its own frame (docs/tile-format.md "Frames"); its box there.
Box into_tile_frame(const Frame& frame, double height_offset, const Mat4& tile, const Vec3& centre, TileContent& c, TileStats& stats) {
  Box b = to_tile_frame(frame, centre, height_offset, tile, c.mesh);
  if (!c.shadow.positions.empty()) b.add(to_tile_frame(frame, centre, height_offset, tile, c.shadow));
  const long doors = static_cast<long>(c.doors.feature_ids.size());
  stats.doors_left_out = static_cast<long>(entrances_to_rows(frame, centre, height_offset, tile, c));
  stats.doors = doors - stats.doors_left_out;
  return b;
}

template <class Node>
LeafOut encode(const Node& leaf, BuiltTile t, const TilerOptions& opt, const Frame& frame) {
  LeafOut out;
  const auto t0 = Clock::now();
  out.frame = tile_frame(frame, {t.centre.x, t.centre.y}, opt.encode.height_offset);
  out.frame_bounds = into_tile_frame(frame, opt.encode.height_offset, out.frame, t.centre, t.content, t.stats);
  // a ground square whose features all lie under others' has nothing to encode
  auto glb = t.content.features.empty() && t.bounds.empty() ? Result<std::vector<uint8_t>>::success({}) : write_glb(t.content, opt.encode);
  out.encode_ms = ms_since(t0);
  if (!glb.ok()) out.error = uri_of(leaf) + ": " + glb.errors.front();
  else out.glb = std::move(*glb.value);
  out.bounds = t.bounds;
  out.centre = t.centre;
  out.max_height = t.max_height;
  out.extra_fallbacks = std::move(t.extra_fallbacks);
  out.stats = t.stats;
  out.geometric_error = t.geometric_error;
  out.level = std::move(t.level);
  return out;
}

// Reports a stage's progress with the run's clock; `base` holds the stage and
// its totals (and, for the levels, every building already done).
struct StageClock {
  const Progress& progress;
  ProgressEvent base;
  Clock::time_point run_start, stage_start = Clock::now();
  void report(std::size_t done, std::size_t buildings_done) const {
    if (!progress) return;
    ProgressEvent e = base;
    e.done = done, e.buildings_done += buildings_done;
    e.elapsed_s = ms_since(run_start) / 1000, e.stage_elapsed_s = ms_since(stage_start) / 1000;
    progress(e);
  }
};

// Stages 9-10 for every tile of `leaves` (`build` makes one); threads pick tiles in turn.
template <class Node, class Build>
std::vector<LeafOut> build_leaves(const std::vector<Node*>& leaves, const TilerOptions& opt, const Frame& frame, const StageClock& clock,
                                  Build build) {
  std::vector<LeafOut> outs(leaves.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0, buildings_done = 0;
  unsigned nthreads = opt.threads > 0 ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  nthreads = std::min<unsigned>(nthreads, std::max<std::size_t>(1, leaves.size()));
  std::mutex progress_mutex;
  // largest leaves first, so no thread is left with a big one at the end;
  // results land by leaf index, so the order of work never shows in the output
  std::vector<std::size_t> order(leaves.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return size_of(*leaves[a]) > size_of(*leaves[b]);
  });
  auto worker = [&] {
    for (std::size_t k; (k = next++) < leaves.size();) {
      const std::size_t i = order[k];
      outs[i] = encode(*leaves[i], build(*leaves[i]), opt, frame);
      std::lock_guard lock(progress_mutex);
      buildings_done += buildings_of(*leaves[i]);
      clock.report(++done, buildings_done);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < nthreads; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  return outs;
}

void inner_nodes(TileNode& n, std::vector<TileNode*>& out) {
  if (n.leaf()) return;
  out.push_back(&n);
  for (auto& k : n.children) inner_nodes(k, out);
}

// Geometric error bottom-up: leaves 0, a generalized tile its measured
// deviation but never less than a child's (3D Tiles: refining must not
// increase the error); inner tiles without content keep the old rule, the
// tallest building below (a building missing from the picture).
void finish_errors(TileNode& n) {
  if (n.leaf()) return;
  double kids = 0;
  for (auto& k : n.children) finish_errors(k), kids = std::max(kids, k.geometric_error);
  n.geometric_error = n.content ? std::max(n.geometric_error, kids) : n.max_height;
}

// The ground stage of a run: features from the lines and areas, then one
// tile per grid square with features (built and encoded like the leaves).
struct GroundRun {
  GroundStats stats;
  std::vector<Incomplete> incomplete;
  std::vector<GroundTile> tiles;
  std::vector<LeafOut> outs;
  std::size_t features = 0, glb_bytes = 0, triangles = 0;
  Counters by_class;
};

template <class ClockFor>
GroundRun build_ground(Prepared& P, const TilerOptions& opt, ClockFor clock_for) {
  GroundRun g;
  g.incomplete = P.source.ground_incomplete;
  // the extent: the buildings (of the whole input, so that every --shard
  // share draws the same grid) and every line (the sea is closed along its border)
  Box extent = P.extent;
  for (const auto& l : P.ground_lines)
    for (const auto& v : l.points) extent.add(Vec3{v.x, v.y, 0});
  const GroundRules& rules = default_ground_rules();
  std::vector<GroundFeature> features =
      make_ground_features(P.ground_lines, P.source.areas, P.frame, extent, rules, opt.ground, g.stats, g.incomplete);
  g.features = features.size();
  for (const auto& f : features) g.by_class.add(ground_class_name(f.cls)), extent.add(f.bounds);
  g.tiles = ground_grid(features, extent, opt.ground.tile_size);
  // --shard: a square belongs to the share of the cell holding its centre
  if (opt.shard.enabled())
    g.tiles.erase(std::remove_if(g.tiles.begin(), g.tiles.end(),
                                 [&](const GroundTile& t) {
                                   const Vec2 c{t.x0 + t.size / 2, t.y0 + t.size / 2};
                                   return shard_of(shard_cell_of(P.frame, c), opt.shard.count) != opt.shard.index;
                                 }),
                  g.tiles.end());
  std::vector<GroundTile*> ptrs;
  for (auto& t : g.tiles) ptrs.push_back(&t);
  // with a DEM the features are draped on the terrain leaves (empty: flat)
  const TerrainNode terrain = terrain_tree(P.ground, opt.terrain);
  const TerrainSurface drape = terrain_surface(P.ground, terrain, opt.terrain);
  g.outs = build_leaves(ptrs, opt, P.frame, clock_for(ptrs.size()),
                        [&](const GroundTile& t) { return build_ground_tile(t, features, rules, opt, &drape); });
  std::sort(g.incomplete.begin(), g.incomplete.end(), [](const Incomplete& a, const Incomplete& b) { return a.id < b.id; });
  return g;
}

// `whole_input`: the features' counts too (with --shard only share 0 reports
// them, as they are the whole input's; every share reports its squares).
json ground_report(const GroundRun& g, std::size_t tiles, bool whole_input) {
  if (!whole_input) return {{"tiles", tiles}, {"glb_bytes", g.glb_bytes}, {"triangles", g.triangles}};
  json incomplete = json::array();
  for (const auto& i : g.incomplete) incomplete.push_back({{"id", i.id}, {"reason", i.reason}});
  json classes = json::object(), invalid = json::object();
  for (const auto& [k, n] : g.by_class.items) classes[k] = n;
  for (const auto& [k, n] : g.stats.invalid.items) invalid[k] = n;
  return {{"features", g.features}, {"from_lines", g.stats.lines}, {"from_areas", g.stats.areas}, {"sea", g.stats.sea},
          {"width_tag", g.stats.width_tag}, {"classes", classes}, {"left_out", invalid}, {"incomplete", incomplete},
          {"tiles", tiles}, {"glb_bytes", g.glb_bytes}, {"triangles", g.triangles}};
}

// The trees of a run (docs/tile-format.md "Trees"): planted from the whole
// input, then one tile per grid square with trees (a --shard run keeps the
// squares of its share, as for the ground), written to `dir`.
struct TreeRun {
  TreeStats stats;
  std::size_t planted = 0, drawn = 0, glb_bytes = 0;
  std::vector<GroundTileOut> tiles;  // as the tileset takes them
  Box bounds;
  std::vector<Incomplete> incomplete;
};

Result<TreeRun> write_trees(const Prepared& P, const TilerOptions& opt, OutputDir& dir) {
  TreeRun r;
  const std::vector<Tree>& trees = P.trees;
  r.stats = P.tree_stats;
  r.planted = trees.size();
  r.incomplete = P.source.tree_incomplete;
  std::sort(r.incomplete.begin(), r.incomplete.end(), [](const Incomplete& a, const Incomplete& b) { return a.id < b.id; });
  // the buildings' grid origin, so that every share draws the same squares
  const Vec2 origin = P.extent.empty() ? Vec2{} : Vec2{P.extent.lo.x, P.extent.lo.y};
  for (const TreeTile& t : tree_grid(trees, origin, opt.trees.tile_size)) {
    const Vec2 c{t.x0 + t.size / 2, t.y0 + t.size / 2};
    if (opt.shard.enabled() && shard_of(shard_cell_of(P.frame, c), opt.shard.count) != opt.shard.index) continue;
    BuiltTreeTile b = build_tree_tile(t, trees, P.frame, opt);
    auto glb = write_tree_glb(b.content, opt.encode);
    if (!glb.ok()) return Result<TreeRun>::failure(tree_tile_uri(t) + ": " + glb.errors.front());
    if (auto w = dir.write(tree_tile_uri(t), glb.value->data(), glb.value->size()); !w.ok())
      return Result<TreeRun>::failure(w.errors.front());
    r.drawn += t.trees.size(), r.glb_bytes += glb.value->size();
    r.bounds.add(b.bounds);
    r.tiles.push_back({tree_tile_uri(t), b.bounds, b.centre, b.frame, b.frame_bounds});
  }
  return Result<TreeRun>::success(std::move(r));
}

// A --shard share other than 0 reports its squares alone (as the ground does): the
// planted trees are the whole input's, share 0 reports them once, merge sums the squares.
json tree_report(const TreeRun& r, bool whole_input) {
  const double per_tree = r.drawn ? static_cast<double>(r.glb_bytes) / static_cast<double>(r.drawn) : 0.0;
  if (!whole_input) return {{"drawn", r.drawn}, {"tiles", r.tiles.size()}, {"glb_bytes", r.glb_bytes}, {"bytes_per_tree", per_tree}};
  json incomplete = json::array(), invalid = json::object();
  for (const auto& i : r.incomplete) incomplete.push_back({{"id", i.id}, {"reason", i.reason}});
  for (const auto& [k, n] : r.stats.invalid_tags.items) invalid[k] = n;
  return {{"planted", r.planted},
          {"by_source", {{"nodes", r.stats.nodes}, {"rows", r.stats.rows}, {"scattered", r.stats.scattered}}},
          {"areas", r.stats.areas},
          {"areas_sparser", r.stats.sparser},
          {"left_out_in_footprint", r.stats.in_footprint},
          {"invalid_tags", invalid},
          {"incomplete", incomplete},
          {"drawn", r.drawn},
          {"tiles", r.tiles.size()},
          {"glb_bytes", r.glb_bytes},
          {"bytes_per_tree", per_tree}};
}

// Terrain errors and bounds bottom-up: a node's error never below a child's
// (refining must not increase it), its box holds its children's.
void finish_terrain(TerrainNode& n) {
  for (auto& k : n.children) {
    finish_terrain(k);
    n.geometric_error = std::max(n.geometric_error, k.geometric_error);
    n.bounds.add(k.bounds);
  }
}

struct TerrainCounts {
  std::size_t tiles = 0, triangles = 0, glb_bytes = 0;
  double max_error_leaves = 0, skirt = 0;
  int levels = 0;
};

// Terrain tiles of a --dem ground, written to `dir` (docs/tile-format.md "Terrain tiles").
Result<TerrainCounts> write_terrain(TerrainNode& root, const Ground& ground, const Frame& frame, const TilerOptions& opt,
                                    OutputDir& dir) {
  using R = Result<TerrainCounts>;
  TerrainCounts n;
  std::vector<TerrainNode*> nodes = terrain_nodes(root);
  // the skirts span the widest gap two neighbours (of any levels) can leave:
  // each lies within its measured error of the ground
  double worst = 0;
  for (TerrainNode* t : nodes)
    worst = std::max(worst, mesh_terrain(ground, t->x0, t->y0, t->size, opt.terrain.cells, t->max_error, 0).max_error);
  n.skirt = 2 * worst + 1.0;
  for (TerrainNode* t : nodes) {
    BuiltTile b = build_terrain_tile(*t, ground, opt.terrain, n.skirt);
    t->frame = tile_frame(frame, {b.centre.x, b.centre.y}, opt.encode.height_offset);
    t->frame_bounds = into_tile_frame(frame, opt.encode.height_offset, t->frame, b.centre, b.content, b.stats);
    auto glb = write_glb(b.content, opt.encode);
    if (!glb.ok()) return R::failure(terrain_uri(*t) + ": " + glb.errors.front());
    t->geometric_error = b.geometric_error, t->bounds = b.bounds, t->centre = b.centre;
    if (t->children.empty()) n.max_error_leaves = std::max(n.max_error_leaves, b.geometric_error);
    n.levels = std::max(n.levels, t->level + 1);
    n.tiles += 1, n.triangles += b.stats.triangles, n.glb_bytes += glb.value->size();
    if (auto w = dir.write(terrain_uri(*t), glb.value->data(), glb.value->size()); !w.ok()) return R::failure(w.errors.front());
  }
  finish_terrain(root);
  return R::success(n);
}

// The shrink guard's view of the run: the buildings with geometry, and the
// input buildings without (refused at reading, or no outline or triangles
// left) with their reasons, by id. An outline represented by its parts has
// its geometry in them and is not named.
ReplacementCounts replacement_counts(std::size_t with_geometry, const RunCounts& counts, const std::vector<Building>& buildings,
                                     const std::vector<uint32_t>& without_geometry,
                                     const std::map<uint32_t, std::vector<std::string>>& extra,
                                     const std::vector<Incomplete>& incomplete) {
  ReplacementCounts n;
  n.with_geometry = with_geometry;
  n.buildings_out = counts.buildings_out;
  std::vector<std::pair<std::string, std::string>> named;
  for (const auto& i : incomplete) named.emplace_back(i.id, i.reason);
  for (uint32_t b : without_geometry) {
    std::vector<std::string> why = buildings[b].fallbacks;
    if (std::find(why.begin(), why.end(), "represented_by_parts") != why.end()) continue;
    if (auto it = extra.find(b); it != extra.end()) why.insert(why.end(), it->second.begin(), it->second.end());
    std::string s;
    for (const auto& w : why) s += (s.empty() ? "" : ",") + w;
    named.emplace_back(buildings[b].source_id, s.empty() ? "no geometry" : s);
  }
  std::sort(named.begin(), named.end());
  for (const auto& [id, why] : named) n.without_geometry.push_back(id + " (" + why + ")");
  return n;
}

}  // namespace

Result<RunOutcome> run_tiler(const TilerOptions& opt, const Progress& progress) {
  Result<RunOutcome> res;
  res.value = RunOutcome{};
  auto fail = [&](RunError e, std::string why) {
    res.value->error = e;
    res.errors.push_back(std::move(why));
    return res;
  };
  const auto t_start = Clock::now();
  json timings;

  // ---- 0: --resume (manifest.h): an output already up to date is kept as it is
  auto inputs = hash_inputs(opt);
  if (!inputs.ok()) return fail(RunError::read, inputs.errors.front());
  std::optional<Manifest> before;
  if (opt.resume) {
    if (auto m = read_manifest(opt.output); m.ok()) before = std::move(*m.value);
    else if (std::filesystem::exists(std::filesystem::path(opt.output) / "manifest.json"))
      res.warnings.push_back("--resume: " + m.errors.front() + "; tiling anew");
  }
  // the files still as written, else tiled anew (with the reason as a warning)
  auto whole = [&](const Manifest& m) {
    const std::string bad = verify_files(opt.output, m);
    if (!bad.empty()) res.warnings.push_back("--resume: " + bad + "; tiling anew");
    return bad.empty();
  };
  auto keep = [&](std::string why) {
    std::ifstream in(std::filesystem::path(opt.output) / "report.json", std::ios::binary);
    res.value->report = json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (res.value->report.is_discarded()) res.value->report = json::object();
    res.value->kept = std::move(why);
    return res;
  };
  if (before && same_run(*before, opt) && same_inputs(before->inputs, *inputs.value) && whole(*before))
    return keep("the same input files and options as the run that wrote it");

  // ---- 1-8: read ... partition
  auto prep = prepare(opt);
  if (!prep.ok()) return fail(RunError::read, prep.errors.front());
  Prepared& P = *prep.value;
  if (before && opt.shard.enabled() && same_run(*before, opt) && before->share_sha256 == P.share_digest && whole(*before)) {
    Manifest m = *before;
    m.inputs = *inputs.value;  // so that the next --resume needs no reading
    if (auto w = rewrite_manifest(opt.output, m); !w.ok()) return fail(RunError::write, w.errors.front());
    return keep("the input changed, but not in this share");
  }
  const std::vector<Building>& buildings = P.buildings;
  timings["read"] = P.read_ms;
  timings["repair"] = P.repair_ms;
  if (!opt.dem.files.empty()) timings["dem"] = P.ground_ms;
  res.warnings.insert(res.warnings.end(), P.warnings.begin(), P.warnings.end());
  double tile_ms = P.partition_ms;

  // ---- 9-10: build_tile and encode, per leaf
  const std::vector<TileNode*> leaves = tile_leaves(P.root);
  ProgressEvent totals;
  totals.total = leaves.size();
  for (const TileNode* l : leaves) totals.buildings_total += l->buildings.size();
  auto stage = [&](const char* name, std::size_t total, std::size_t buildings_before = 0) {
    ProgressEvent e = totals;
    e.stage = name, e.total = total, e.buildings_done = buildings_before;
    return StageClock{progress, e, t_start};
  };
  stage("read", leaves.size()).report(0, 0);
  const auto t_leaves = Clock::now();
  std::vector<LeafOut> outs = build_leaves(leaves, opt, P.frame, stage("tiles", leaves.size()),
                                           [&](const TileNode& n) { return build_tile(n, buildings, opt); });
  const double leaves_wall = ms_since(t_leaves);

  // ---- generalized inner tiles (docs/tile-format.md "Levels"): cells, then every inner node
  std::vector<TileNode*> inner;
  double cells_ms = 0, inner_wall = 0;
  CellMap cells;
  std::vector<LeafOut> inner_outs;
  if (opt.generalize.enabled && !leaves.empty()) {
    const auto tc = Clock::now();
    cells = locate_cells(P.lines, buildings, opt.generalize.cells);
    cells_ms = ms_since(tc);
    inner_nodes(P.root, inner);
    const auto ti = Clock::now();
    inner_outs = build_leaves(inner, opt, P.frame, stage("levels", inner.size(), totals.buildings_total),
                              [&](const TileNode& n) { return build_generalized_tile(n, buildings, cells, opt); });
    inner_wall = ms_since(ti);
  }

  // ---- ground features and their tiles (docs/tile-format.md "Ground features")
  const auto tg = Clock::now();
  GroundRun ground;
  if (opt.ground.enabled)
    ground = build_ground(P, opt, [&](std::size_t n) { return stage("ground", n, totals.buildings_total); });
  const double ground_ms = ms_since(tg);

  // ---- write the tiles (staging dir, swapped in at the end)
  auto t = Clock::now();
  auto dir = OutputDir::begin(opt.output);
  if (!dir.ok()) return fail(RunError::write, dir.errors.front());
  res.warnings.insert(res.warnings.end(), dir.warnings.begin(), dir.warnings.end());
  double model_ms = 0, derive_ms = 0, encode_ms = 0;
  RunCounts counts;
  std::vector<Incomplete> incomplete = P.source.incomplete;
  for (uint32_t b : P.orphans)
    incomplete.push_back({buildings[b].source_id, "no geometry, and no building with geometry in its shard cell to join"});
  std::map<uint32_t, std::vector<std::string>> extra;
  std::vector<uint32_t> without_geometry;
  std::vector<bool> placed(buildings.size(), false);
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    LeafOut& o = outs[i];
    TileNode& leaf = *leaves[i];
    leaf.bounds = o.bounds;
    leaf.centre = o.centre;
    leaf.frame = o.frame, leaf.frame_bounds = o.frame_bounds;
    leaf.max_height = o.max_height;
    model_ms += o.stats.model_ms, derive_ms += o.stats.derive_ms, encode_ms += o.encode_ms;
    for (auto& [b, why] : o.extra_fallbacks) extra[b].push_back(why);
    for (uint32_t b : leaf.buildings) placed[b] = true;
    if (!o.error.empty()) {
      // a tile that cannot be encoded: its buildings are reported, not lost;
      // the leaf keeps its place in the tileset without content
      for (uint32_t b : leaf.buildings) incomplete.push_back({buildings[b].source_id, "tile encoding failed: " + o.error});
      res.warnings.push_back(o.error);
      leaf.buildings.clear();
      continue;
    }
    counts.vertices += o.stats.vertices, counts.triangles += o.stats.triangles, counts.outline_edges += o.stats.edges;
    counts.glb_bytes += o.glb.size();
    counts.shadow.casters += o.stats.shadow.casters, counts.shadow.repaired += o.stats.shadow.repaired;
    counts.shadow.left_out += o.stats.shadow.left_out, counts.shadow.quads += o.stats.shadow.quads;
    counts.doors += o.stats.doors, counts.doors_left_out += o.stats.doors_left_out;
    counts.buildings_out += leaf.buildings.size();
    // a row without triangles: no footprint left after repair, or not even its hull extruded (build_tile)
    for (uint32_t b : leaf.buildings) {
      const auto it = extra.find(b);
      if (buildings[b].footprint.empty() ||
          (it != extra.end() && std::find(it->second.begin(), it->second.end(), "no_geometry") != it->second.end()))
        without_geometry.push_back(b);
    }
    if (auto w = dir.value->write(tile_uri(leaf), o.glb.data(), o.glb.size()); !w.ok())
      return fail(RunError::write, w.errors.front());
    std::vector<uint8_t>().swap(o.glb);
  }
  double generalize_ms = cells_ms;
  GenLevel gen_counts;
  for (std::size_t i = 0; i < inner.size(); ++i) {
    LeafOut& o = inner_outs[i];
    TileNode& n = *inner[i];
    generalize_ms += o.stats.model_ms;
    derive_ms += o.stats.derive_ms, encode_ms += o.encode_ms;
    gen_counts.merged += o.level.merged, gen_counts.outliers += o.level.outliers;
    gen_counts.below_pixel += o.level.below_pixel, gen_counts.cells += o.level.cells;
    if (!o.error.empty()) {
      // an inner tile that cannot be encoded: the leaves below still show every building
      res.warnings.push_back(o.error);
      continue;
    }
    if (o.bounds.empty()) continue;  // nothing below with geometry
    n.content = true;
    n.content_bounds = o.bounds;
    n.centre = o.centre;
    n.frame = o.frame, n.frame_bounds = o.frame_bounds;
    n.geometric_error = o.geometric_error;
    counts.generalized_tiles += 1;
    counts.generalized_solids += o.level.solid_count;
    counts.generalized_triangles += o.stats.triangles;
    counts.generalized_glb_bytes += o.glb.size();
    if (auto w = dir.value->write(tile_uri(n), o.glb.data(), o.glb.size()); !w.ok())
      return fail(RunError::write, w.errors.front());
    std::vector<uint8_t>().swap(o.glb);
  }
  Box ground_bounds;
  std::vector<GroundTileOut> ground_tiles;
  for (std::size_t i = 0; i < ground.tiles.size(); ++i) {
    LeafOut& o = ground.outs[i];
    encode_ms += o.encode_ms;
    for (const auto& fb : o.extra_fallbacks) ground.stats.invalid.add(fb.second);
    if (!o.error.empty()) {
      // the square's features are reported, the other squares still show theirs
      res.warnings.push_back(o.error);
      ground.incomplete.push_back({ground_tile_uri(ground.tiles[i]), "ground tile encoding failed: " + o.error});
      continue;
    }
    if (o.glb.empty()) continue;
    ground.glb_bytes += o.glb.size();
    ground.triangles += o.stats.triangles;
    ground_bounds.add(o.bounds);
    ground_tiles.push_back({ground_tile_uri(ground.tiles[i]), o.bounds, o.centre, o.frame, o.frame_bounds});
    if (auto w = dir.value->write(ground_tile_uri(ground.tiles[i]), o.glb.data(), o.glb.size()); !w.ok())
      return fail(RunError::write, w.errors.front());
    std::vector<uint8_t>().swap(o.glb);
  }
  counts.generalized_merged = gen_counts.merged, counts.generalized_outliers = gen_counts.outliers;
  counts.generalized_below_pixel = gen_counts.below_pixel;
  counts.cells = cells.cells, counts.cell_fallback = cells.huge + cells.outside, counts.street_segments = cells.segments;
  counts.landmark_tier = P.landmark_tier;
  Counters fallbacks;
  for (uint32_t i = 0; i < buildings.size(); ++i) {
    for (const auto& f : buildings[i].fallbacks) fallbacks.add(f);
    if (auto it = extra.find(i); it != extra.end())
      for (const auto& why : it->second) fallbacks.add(why);
  }
  std::sort(incomplete.begin(), incomplete.end(), [](const Incomplete& a, const Incomplete& b) { return a.id < b.id; });

  // ---- 11: tileset
  if (leaves.empty())
    res.warnings.push_back(opt.shard.enabled() ? "shard " + std::to_string(opt.shard.index) + "/" + std::to_string(opt.shard.count) +
                                                     " holds no buildings with geometry: its tileset is empty"
                                               : "no buildings with geometry: the tileset is empty");
  finish_bounds(P.root);
  finish_errors(P.root);
  // ---- trees (docs/tile-format.md "Trees")
  const auto ttrees = Clock::now();
  TreeRun trees;
  if (opt.trees.enabled) {
    auto tr = write_trees(P, opt, *dir.value);
    if (!tr.ok()) return fail(RunError::write, tr.errors.front());
    trees = std::move(*tr.value);
  }
  const double trees_ms = ms_since(ttrees);
  P.root.bounds.add(ground_bounds);
  P.root.bounds.add(trees.bounds);
  json tileset = make_tileset(P.root, P.frame, "merian-tiler " MERIAN_VERSION);
  if (!ground_tiles.empty()) add_ground(tileset, ground_tiles, P.root);
  if (!trees.tiles.empty()) add_ground(tileset, trees.tiles, P.root);
  TerrainNode terrain = terrain_tree(P.ground, opt.terrain);
  TerrainCounts terrain_counts;
  double terrain_ms = 0;
  if (terrain.size > 0) {
    const auto tt = Clock::now();
    auto tc = write_terrain(terrain, P.ground, P.frame, opt, *dir.value);
    if (!tc.ok()) return fail(RunError::write, tc.errors.front());
    terrain_counts = *tc.value;
    tileset = add_terrain(tileset, terrain, P.ground, P.frame);
    terrain_ms = ms_since(tt);
  }
  if (auto w = dir.value->write("tileset.json", canonical_json(tileset)); !w.ok()) return fail(RunError::write, w.errors.front());
  tile_ms += ms_since(t);

  // ---- 12: report
  counts.buildings_in = P.source_buildings + P.source.incomplete.size();
  counts.parts = P.parts;
  counts.represented_by_parts = P.represented_by_parts;
  counts.party_wall_buildings = P.party_wall_buildings;
  counts.incomplete = incomplete.size();
  counts.tiles = leaves.size();
  counts.landmarks = P.landmarks;
  // stage times: model/derive/encode are summed over the worker threads;
  // `tiles_wall` is the wall time of that parallel part.
  timings["model"] = model_ms;
  timings["derive"] = derive_ms;
  timings["encode"] = encode_ms;
  timings["tiles_wall"] = leaves_wall;
  // generalization: cells plus the aggregation of every inner tile (summed over threads);
  // its edges, shadows and encoding count in derive and encode, `levels_wall` is its wall time
  timings["generalize"] = generalize_ms;
  timings["levels_wall"] = inner_wall;
  timings["tile"] = tile_ms;
  timings["ground"] = ground_ms;
  if (opt.trees.enabled) timings["trees"] = P.trees_ms + trees_ms;
  timings["total"] = ms_since(t_start);
  if (terrain.size > 0) timings["terrain"] = terrain_ms;
  json report = make_report(opt, P.source.inputs, P.frame, counts, fallbacks, incomplete, P.invalid_tags, timings);
  const std::size_t with_geometry = counts.buildings_out - without_geometry.size();
  // buildings no leaf holds are named too: the partition places footprint-less
  // rows beside buildings with a footprint, so when none has one they get no tile
  for (uint32_t b = 0; b < buildings.size(); ++b)
    if (!placed[b]) without_geometry.push_back(b);
  report["counts"]["buildings_with_geometry"] = with_geometry;
  const bool whole_input = !opt.shard.enabled() || opt.shard.index == 0;
  if (opt.ground.enabled) report["ground"] = ground_report(ground, ground_tiles.size(), whole_input);
  if (opt.trees.enabled) report["trees"] = tree_report(trees, whole_input);
  if (opt.shard.enabled()) report["shard"] = shard_report(opt, P.shard_cells, leaves.empty());
  // the work bounds (roof_skeleton_bounded) give the same roofs on any
  // machine; only the wall-clock guard against a hang does not
  if (const long late = fallbacks.get("roof_skeleton_timeout"); late > 0) {
    report["load_dependent"] = {{"roof_skeleton_timeout", late}};
    res.warnings.push_back(std::to_string(late) +
                           " straight-skeleton calls hit the wall-clock guard (--skeleton-timeout): those roofs depend on "
                           "the machine's load");
  }
  if (!P.ground.flat()) {
    const auto measured = std::count(P.ground.measured.begin(), P.ground.measured.end(), 1);
    report["terrain"] = {{"dem", opt.dem.files},
                        {"spacing", P.ground.spacing},
                        {"nodes", P.ground.heights.size()},
                        {"nodes_measured", measured},
                        {"terrain_error", opt.terrain.error},
                        {"terrain_tiles", terrain_counts.tiles},
                        {"terrain_levels", terrain_counts.levels},
                        {"terrain_triangles", terrain_counts.triangles},
                        {"terrain_glb_bytes", terrain_counts.glb_bytes},
                        {"terrain_max_error", terrain_counts.max_error_leaves},
                        {"terrain_skirt", terrain_counts.skirt},
                        {"sea_nodes_lowered", P.sea_nodes_lowered}};
  }
  const std::string report_text = canonical_json(report);
  if (auto w = dir.value->write("report.json", report_text); !w.ok()) return fail(RunError::write, w.errors.front());
  dir.value->note("report.json", report_sha256(report_text));
  const Manifest manifest{"merian-tiler " MERIAN_VERSION, *inputs.value, manifest_options(opt), P.share_digest, dir.value->hashes()};
  if (auto w = dir.value->write("manifest.json", canonical_json(manifest_json(manifest))); !w.ok())
    return fail(RunError::write, w.errors.front());
  if (auto g = check_replacement(
          opt.output, replacement_counts(with_geometry, counts, buildings, without_geometry, extra, incomplete),
          opt.allow_shrink);
      !g.ok())
    return fail(RunError::shrink, g.errors.front());
  if (auto c = dir.value->commit(); !c.ok()) return fail(RunError::write, c.errors.front());
  stage("write", leaves.size()).report(leaves.size(), totals.buildings_total);
  res.value->report = std::move(report);
  return res;
}

}  // namespace merian
