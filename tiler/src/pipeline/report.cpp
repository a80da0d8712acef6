// Stage 12 of pipeline.h: report.json (docs/tile-format.md "report.json").
#include "merian/pipeline.h"

namespace merian {

nlohmann::json make_report(const TilerOptions& opt, const std::vector<std::string>& inputs, const Frame& frame,
                           const RunCounts& n, const Counters& fallbacks, const std::vector<Incomplete>& incomplete,
                           const Counters& invalid_tags, const nlohmann::json& timings_ms) {
  using json = nlohmann::json;
  const json counts = {{"buildings_in", n.buildings_in},
                       {"buildings_out", n.buildings_out},
                       {"parts", n.parts},
                       {"represented_by_parts", n.represented_by_parts},
                       {"party_wall_buildings", n.party_wall_buildings},
                       {"incomplete", n.incomplete},
                       {"tiles", n.tiles},
                       {"vertices", n.vertices},
                       {"triangles", n.triangles},
                       {"outline_edges", n.outline_edges},
                       {"glb_bytes", n.glb_bytes},
                       {"shadow_casters", n.shadow.casters},
                       {"shadow_repaired", n.shadow.repaired},
                       {"shadow_left_out", n.shadow.left_out},
                       {"shadow_quads", n.shadow.quads},
                       {"doors", n.doors},
                       {"doors_left_out", n.doors_left_out},
                       {"landmarks", n.landmarks.placed},
                       {"landmarks_by_id", n.landmarks.by_id},
                       {"landmarks_by_overlap", n.landmarks.by_overlap},
                       {"landmarks_added", n.landmarks.added},
                       {"replaced_by_landmark", n.landmarks.replaced}};
  json fb = json::object(), inv = json::object(), inc = json::array();
  for (const auto& [k, v] : fallbacks.items) fb[k] = v;
  for (const auto& [k, v] : invalid_tags.items) inv[k] = v;
  for (const auto& i : incomplete) inc.push_back({{"id", i.id}, {"reason", i.reason}});
  json report = {{"input", {{"files", inputs}, {"origin", {{"lon", frame.lon0}, {"lat", frame.lat0}, {"height", frame.h0}}}}},
          {"options",
           {{"max_features_per_tile", opt.partition.max_features_per_tile},
            {"max_depth", opt.partition.max_depth},
            {"position_error", opt.encode.position_error},
            {"height_offset", opt.encode.height_offset},
            {"normal_bits", opt.encode.normal_bits},
            {"crease_degrees", opt.edges.crease_degrees},
            {"level_height", opt.heights.level_height},
            {"default_height", opt.heights.default_height},
            {"max_height", opt.heights.max_height}}},
          {"counts", counts},
          {"fallbacks", fb},
          {"incomplete", inc},
          {"invalid_tags", inv},
          {"timings_ms", timings_ms}};
  if (opt.generalize.enabled)
    report["generalization"] = {{"tiles", n.generalized_tiles},
                                {"solids", n.generalized_solids},
                                {"triangles", n.generalized_triangles},
                                {"glb_bytes", n.generalized_glb_bytes},
                                {"merged", n.generalized_merged},
                                {"outliers", n.generalized_outliers},
                                {"below_pixel", n.generalized_below_pixel},
                                {"landmark_tier", n.landmark_tier},
                                {"cells", n.cells},
                                {"cell_fallback", n.cell_fallback},
                                {"street_segments", n.street_segments},
                                {"pixels_per_tile", opt.generalize.pixels_per_tile}};
  return report;
}

nlohmann::json options_record(const TilerOptions& o) {
  // everything that shapes the tiles; not where they go (output, allow_shrink)
  // nor how many threads or processes make them (the output does not depend on it)
  const auto& r = o.roofs;
  const auto& g = o.generalize;
  std::vector<std::string> inputs;
  for (const auto& i : o.inputs) inputs.push_back(shown_source(i));  // never a password
  return {{"inputs", inputs},
          {"landmarks", o.landmarks},
          {"dem", {{"files", o.dem.files}, {"spacing", o.dem.spacing}, {"margin", o.dem.margin}}},
          {"terrain", {{"error", o.terrain.error}, {"cells", o.terrain.cells}}},
          {"repair", {{"snap", o.repair.snap}, {"collinear_sine", o.repair.collinear_sine}, {"min_area", o.repair.min_area}}},
          {"heights",
           {{"level_height", o.heights.level_height}, {"default_height", o.heights.default_height}, {"max_height", o.heights.max_height}}},
          {"roofs",
           {{"lod2", r.lod2}, {"default_shape", r.default_shape}, {"default_angle", r.default_angle},
            {"max_roof_fraction", r.max_roof_fraction}, {"half_hip_fraction", r.half_hip_fraction},
            {"roof_height_scale", r.roof_height_scale}, {"body_height_scale", r.body_height_scale},
            {"simplify_tolerance", r.simplify_tolerance}, {"skeleton_timeout_ms", r.skeleton_timeout_ms},
            {"skeleton_fault", r.skeleton_fault}, {"force_method", r.force_method}}},
          {"edges", {{"crease_degrees", o.edges.crease_degrees}, {"roof_crease_degrees", o.edges.roof_crease_degrees}}},
          {"shadows", {{"enabled", o.shadows.enabled}, {"weld", o.shadows.weld}}},
          {"partition", {{"max_features_per_tile", o.partition.max_features_per_tile}, {"max_depth", o.partition.max_depth}}},
          {"encode",
           {{"position_error", o.encode.position_error}, {"normal_bits", o.encode.normal_bits},
            {"position_bits", o.encode.position_bits}, {"speed", o.encode.speed}, {"height_offset", o.encode.height_offset}}},
          {"generalize",
           {{"enabled", g.enabled}, {"landmark_rules", g.landmark_rules}, {"max_cell_area", g.cells.max_cell_area},
            {"pixels_per_tile", g.pixels_per_tile}, {"outlier_factor", g.outlier_factor},
            {"outlier_min_excess", g.outlier_min_excess}, {"grid_pixels", g.grid_pixels}, {"min_grid", g.min_grid}}},
          {"ground",
           {{"enabled", o.ground.enabled}, {"tile_size", o.ground.tile_size}, {"lift", o.ground.lift},
            {"max_segment_error", o.ground.max_segment_error}}},
          {"trees",
           {{"enabled", o.trees.enabled}, {"density", o.trees.density}, {"max_per_area", o.trees.max_per_area},
            {"tile_size", o.trees.tile_size}}},
          {"shards", o.shard.count}};
}

nlohmann::json shard_report(const TilerOptions& opt, std::size_t cells, bool empty) {
  return {{"index", opt.shard.index},
          {"count", opt.shard.count},
          {"grid", "web-mercator"},
          {"level", kShardLevel},
          {"cells", cells},
          {"empty", empty},
          {"options", options_record(opt)}};
}

}  // namespace merian
