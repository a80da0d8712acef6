// One tiler run: the stages of pipeline.h in order, timed, counted, and
// written atomically (output_dir.h). Leaves are built on a small thread pool;
// results are written in leaf order, so the output does not depend on
// scheduling.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <thread>

#include "merian/tiler.h"
#include "merian/shadow_volume.h"
#include "../model/geometry2d.h"
#include "output_dir.h"

namespace merian {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

void collect_leaves(TileNode& n, std::vector<TileNode*>& out) {
  if (n.leaf()) out.push_back(&n);
  for (auto& k : n.children) collect_leaves(k, out);
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

struct LeafOut {
  std::vector<uint8_t> glb;
  std::string error;
  double model_ms = 0, derive_ms = 0, encode_ms = 0;
  std::size_t vertices = 0, triangles = 0, edges = 0;
  std::vector<std::pair<uint32_t, std::string>> extra_fallbacks;  // building, reason
  ShadowStats shadow;
};

LeafOut build_leaf(TileNode& leaf, const std::vector<Building>& bs, const TilerOptions& opt) {
  LeafOut out;
  TileContent c = leaf_content(leaf, bs, opt, out.extra_fallbacks, &out.model_ms, &out.derive_ms);
  auto t1 = Clock::now();
  // shadow volumes of the finished meshes; casters left out are counted
  out.shadow = derive_shadow_volumes(c.mesh, ShadowOptions{}, c.shadow);
  out.derive_ms += ms_since(t1);
  auto t2 = Clock::now();
  auto glb = write_glb(c, opt.encode);
  out.encode_ms = ms_since(t2);
  if (!glb.ok()) out.error = tile_uri(leaf) + ": " + glb.errors.front();
  else out.glb = std::move(*glb.value);
  out.vertices = c.mesh.vertex_count();
  out.triangles = c.mesh.indices.size() / 3;
  out.edges = c.edges.lines.size() / 2;
  return out;
}

}  // namespace

TileContent leaf_content(TileNode& leaf, const std::vector<Building>& bs, const TilerOptions& opt,
                         std::vector<std::pair<uint32_t, std::string>>& extras, double* model_ms, double* derive_ms) {
  TileContent c;
  std::vector<uint32_t> scratch;
  Box bounds;
  for (uint32_t i : leaf.buildings)
    for (const auto& p : bs[i].footprint)
      for (const auto& v : p.outer)
        bounds.add(Vec3{v.x, v.y, bs[i].min_height * opt.roofs.body_height_scale}),
            bounds.add(Vec3{v.x, v.y, scaled_top(bs[i], opt.roofs)});
  if (bounds.empty()) bounds.add(Vec3{bs[leaf.buildings[0]].centroid.x, bs[leaf.buildings[0]].centroid.y, 0});
  leaf.centre = {(bounds.lo.x + bounds.hi.x) / 2, (bounds.lo.y + bounds.hi.y) / 2, 0};
  leaf.bounds = bounds;
  double mms = 0, dms = 0;
  for (uint32_t fid = 0; fid < leaf.buildings.size(); ++fid) {
    const Building& b = bs[leaf.buildings[fid]];
    leaf.max_height = std::max(leaf.max_height, scaled_top(b, opt.roofs));
    auto t0 = Clock::now();
    const std::size_t first = c.mesh.indices.size();
    std::string extra;
    RoofOutcome roof;
    bool made = b.footprint.empty();
    if (!made && !b.landmark.empty()) {
      emit_landmark(b, leaf.centre, fid, c.mesh);
      made = true;
    }
    if (!made && opt.roofs.lod2) {
      made = build_lod2(b, leaf.centre, fid, opt.roofs, c.mesh, roof);
      for (const auto& f : roof.fallbacks) extras.emplace_back(leaf.buildings[fid], f);
    }
    if (!made && !extrude_lod1(b, leaf.centre, fid, c.mesh, scratch)) {
      // CGAL had to add vertices or lost triangles: the hull always works
      Building hull = b;
      Ring pts;
      for (const auto& p : b.footprint) pts.insert(pts.end(), p.outer.begin(), p.outer.end());
      hull.footprint = {{geo2::convex_hull(pts), {}}};
      extra = "triangulation_convex_hull";
      if (!extrude_lod1(hull, leaf.centre, fid, c.mesh, scratch)) extra = "no_geometry";
      extras.emplace_back(leaf.buildings[fid], extra);
    }
    auto t1 = Clock::now();
    mms += std::chrono::duration<double, std::milli>(t1 - t0).count();
    derive_edges(c.mesh, first, opt.edges, c.edges);
    dms += ms_since(t1);
    FeatureRow row;
    row.source_id = b.source_id;
    row.name = b.name;
    row.building = b.building;
    row.roof_shape = b.roof.shape;
    row.roof_colour = b.roof.colour;
    std::vector<std::string> fb = b.fallbacks;
    fb.insert(fb.end(), roof.fallbacks.begin(), roof.fallbacks.end());
    if (!extra.empty()) fb.push_back(extra);
    row.fallbacks = join(fb);
    row.height = static_cast<float>(b.height);
    row.min_height = static_cast<float>(b.min_height);
    row.levels = static_cast<int16_t>(b.levels);
    c.features.push_back(std::move(row));
  }
  if (model_ms) *model_ms += mms;
  if (derive_ms) *derive_ms += dms;
  return c;
}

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

  auto prep = prepare(opt);
  if (!prep.ok()) return fail(RunError::read, prep.errors.front());
  Prepared& P = *prep.value;
  SourceData& src = P.source;
  std::vector<Building>& buildings = P.buildings;
  const Frame& frame = P.frame;
  TileNode& root = P.root;
  Counters& invalid_tags = P.invalid_tags;
  Counters fallbacks;
  const std::size_t parts = P.parts;
  const long represented = P.represented_by_parts;
  timings["read"] = P.read_ms;
  timings["repair"] = P.repair_ms;
  std::vector<TileNode*> leaves;
  if (!buildings.empty()) collect_leaves(root, leaves);
  double tile_ms = P.partition_ms;

  // ---- per leaf: model, derive, encode (threads pick leaves in turn)
  std::vector<LeafOut> outs(leaves.size());
  std::atomic<std::size_t> next{0}, done{0};
  unsigned nthreads = opt.threads > 0 ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  nthreads = std::min<unsigned>(nthreads, std::max<std::size_t>(1, leaves.size()));
  std::mutex progress_mutex;
  // largest leaves first, so no thread is left with a big one at the end;
  // results land by leaf index, so the order of work never shows in the output
  std::vector<std::size_t> order(leaves.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return leaves[a]->buildings.size() > leaves[b]->buildings.size();
  });
  auto worker = [&] {
    for (std::size_t k; (k = next++) < leaves.size();) {
      const std::size_t i = order[k];
      outs[i] = build_leaf(*leaves[i], buildings, opt);
      const std::size_t d = ++done;
      if (progress) {
        std::lock_guard lock(progress_mutex);
        progress("tiles", d, leaves.size());
      }
    }
  };
  const auto t_leaves = Clock::now();
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < nthreads; ++k) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  const double leaves_wall = ms_since(t_leaves);

  // ---- write (staging dir, then swap)
  auto t = Clock::now();
  auto dir = OutputDir::begin(opt.output);
  if (!dir.ok()) return fail(RunError::write, dir.errors.front());
  double model_ms = 0, derive_ms = 0, encode_ms = 0;
  std::size_t vertices = 0, triangles = 0, edges = 0, glb_bytes = 0, features_out = 0;
  ShadowStats shadow;
  std::vector<Incomplete> incomplete = src.incomplete;
  std::map<uint32_t, std::vector<std::string>> extra;
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    LeafOut& o = outs[i];
    model_ms += o.model_ms, derive_ms += o.derive_ms, encode_ms += o.encode_ms;
    for (auto& [b, why] : o.extra_fallbacks) extra[b].push_back(why);
    if (!o.error.empty()) {
      // a tile that cannot be encoded: its buildings are reported, not lost
      for (uint32_t b : leaves[i]->buildings) incomplete.push_back({buildings[b].source_id, "tile encoding failed: " + o.error});
      res.warnings.push_back(o.error);
      leaves[i]->buildings.clear();
      continue;
    }
    vertices += o.vertices, triangles += o.triangles, edges += o.edges, glb_bytes += o.glb.size();
    shadow.casters += o.shadow.casters, shadow.repaired += o.shadow.repaired, shadow.left_out += o.shadow.left_out;
    shadow.quads += o.shadow.quads;
    features_out += leaves[i]->buildings.size();
    if (auto w = dir.value->write(tile_uri(*leaves[i]), o.glb.data(), o.glb.size()); !w.ok())
      return fail(RunError::write, w.errors.front());
    std::vector<uint8_t>().swap(o.glb);
  }
  for (uint32_t i = 0; i < buildings.size(); ++i) {
    for (const auto& f : buildings[i].fallbacks) fallbacks.add(f);
    if (auto it = extra.find(i); it != extra.end())
      for (const auto& why : it->second) fallbacks.add(why);
  }
  std::sort(incomplete.begin(), incomplete.end(), [](const Incomplete& a, const Incomplete& b) { return a.id < b.id; });
  if (leaves.empty()) {
    // nothing to draw: still a valid tileset (a root without content), so
    // that consumers need no special case
    res.warnings.push_back("no buildings with geometry: the tileset is empty");
    root = TileNode{};
    root.bounds.add(Vec3{-0.5, -0.5, 0});
    root.bounds.add(Vec3{0.5, 0.5, 1});
    nlohmann::json ts = make_tileset(root, frame, "merian-tiler " MERIAN_VERSION);
    ts["root"].erase("content");
    ts["root"]["transform"] = frame.enu_to_ecef;
    ts["root"]["boundingVolume"] = {{"box", {0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.5}}};
    if (auto w = dir.value->write("tileset.json", canonical_json(ts)); !w.ok()) return fail(RunError::write, w.errors.front());
  } else {
    finish_bounds(root);
    const json tileset = make_tileset(root, frame, "merian-tiler " MERIAN_VERSION);
    if (auto w = dir.value->write("tileset.json", canonical_json(tileset)); !w.ok()) return fail(RunError::write, w.errors.front());
  }
  tile_ms += ms_since(t);

  json counts = {{"buildings_in", P.source_buildings + src.incomplete.size()},
                 {"buildings_out", features_out},
                 {"parts", parts},
                 {"represented_by_parts", represented},
                 {"party_wall_buildings", P.party_wall_buildings},
                 {"incomplete", incomplete.size()},
                 {"tiles", leaves.size()},
                 {"vertices", vertices},
                 {"triangles", triangles},
                 {"outline_edges", edges},
                 {"glb_bytes", glb_bytes},
                 {"shadow_casters", shadow.casters},
                 {"shadow_repaired", shadow.repaired},
                 {"shadow_left_out", shadow.left_out},
                 {"shadow_quads", shadow.quads},
                 {"landmarks", P.landmarks.placed},
                 {"landmarks_by_id", P.landmarks.by_id},
                 {"landmarks_by_overlap", P.landmarks.by_overlap},
                 {"landmarks_added", P.landmarks.added},
                 {"replaced_by_landmark", P.landmarks.replaced}};
  json fb = json::object(), inv = json::object(), inc = json::array();
  for (const auto& [k, v] : fallbacks.items) fb[k] = v;
  for (const auto& [k, v] : invalid_tags.items) inv[k] = v;
  for (const auto& i : incomplete) inc.push_back({{"id", i.id}, {"reason", i.reason}});
  // stage times: model/derive/encode are summed over the worker threads;
  // `tiles_wall` is the wall time of that parallel part.
  timings["model"] = model_ms;
  timings["derive"] = derive_ms;
  timings["encode"] = encode_ms;
  timings["tiles_wall"] = leaves_wall;
  timings["tile"] = tile_ms;
  timings["total"] = ms_since(t_start);
  json report = {{"input", {{"files", src.inputs}, {"origin", {{"lon", frame.lon0}, {"lat", frame.lat0}, {"height", frame.h0}}}}},
                 {"options",
                  {{"max_features_per_tile", opt.partition.max_features_per_tile},
                   {"max_depth", opt.partition.max_depth},
                   {"position_error", opt.encode.position_error},
                   {"normal_bits", opt.encode.normal_bits},
                   {"crease_degrees", opt.edges.crease_degrees},
                   {"level_height", opt.heights.level_height},
                   {"default_height", opt.heights.default_height},
                   {"max_height", opt.heights.max_height}}},
                 {"counts", counts},
                 {"fallbacks", fb},
                 {"incomplete", inc},
                 {"invalid_tags", inv},
                 {"timings_ms", timings}};
  if (auto w = dir.value->write("report.json", canonical_json(report)); !w.ok()) return fail(RunError::write, w.errors.front());
  if (auto c = dir.value->commit(); !c.ok()) return fail(RunError::write, c.errors.front());
  res.value->report = std::move(report);
  return res;
}

}  // namespace merian
