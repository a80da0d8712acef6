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

}  // namespace merian
