// The whole tiler run (read → ... → tileset.json + report.json), used by the
// CLI and by the end-to-end tests.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "merian/pipeline.h"

namespace merian {

struct TilerOptions {
  std::vector<std::string> inputs;
  std::vector<std::string> landmarks;  // --landmarks CityJSON files (src/model/landmarks.cpp)
  std::string output;  // directory; replaced atomically at the end
  RepairOptions repair;
  HeightOptions heights;
  RoofOptions roofs;
  EdgeOptions edges;
  PartitionOptions partition;
  EncodeOptions encode;
  int threads = 0;  // 0: one per CPU
  static TilerOptions defaults() { return {}; }
};

// What went wrong, for the CLI's exit code.
enum class RunError { none, read, encode, write };

struct RunOutcome {
  RunError error = RunError::none;
  nlohmann::json report;  // report.json as written
};

// The run up to the tiles: read, frame, repair, heights, parts, partition.
struct Prepared {
  SourceData source;  // buildings moved out; inputs and incomplete kept
  std::size_t source_buildings = 0;
  Frame frame;
  std::vector<Building> buildings;  // sorted by source id
  TileNode root;
  Counters invalid_tags;
  std::size_t parts = 0;
  long represented_by_parts = 0;
  long party_wall_buildings = 0;  // buildings with Roof::party_ridge (find_party_walls)
  LandmarkStats landmarks;
  double read_ms = 0, repair_ms = 0, partition_ms = 0;
};
Result<Prepared> prepare(const TilerOptions& opt);

// One leaf's content: LoD2 solids (roofs.cpp; LoD1 prisms with --lod1, or
// the convex hull's prism if everything else fails), principal
// edges, property rows. Sets the leaf's centre, bounds and max_height.
// `extra` receives (building index, fallback) for fallbacks taken here.
TileContent leaf_content(TileNode& leaf, const std::vector<Building>& buildings, const TilerOptions& opt,
                         std::vector<std::pair<uint32_t, std::string>>& extra, double* model_ms = nullptr,
                         double* derive_ms = nullptr);

// Progress callback: (stage, done, total).
using Progress = std::function<void(const char*, std::size_t, std::size_t)>;

Result<RunOutcome> run_tiler(const TilerOptions& opt, const Progress& progress = {});

}  // namespace merian
