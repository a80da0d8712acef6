// The whole tiler run: the stages of pipeline.h chained in order
// (src/pipeline/run.cpp), used by the CLI, the benchmark and the end-to-end
// tests.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "merian/pipeline.h"

namespace merian {

// SIGTERM/SIGINT: removes the staging dir of the output being written and
// exits with kExitInterrupted (src/pipeline/interrupt.h). Blocks both
// signals and starts the thread that takes them: call once from main before
// any other thread starts (threads inherit the signal mask).
void install_interrupt_handler();

// What went wrong, for the CLI's exit code.
enum class RunError { none, read, encode, write, shrink };

struct RunOutcome {
  RunError error = RunError::none;
  nlohmann::json report;  // report.json as written (or as kept)
  // --resume found the output up to date and left it as it was: why (else "")
  std::string kept;
};

// The run up to the tiles: stages 1-8 of pipeline.h (read ... party walls,
// partition), timed.
struct Prepared {
  SourceData source;  // buildings moved out; inputs and incomplete kept
  std::size_t source_buildings = 0;
  Frame frame;
  Ground ground;  // the ground of the run (merian/ground.h): the plane z = 0 without --dem
  std::vector<Building> buildings;  // sorted by source id
  TileNode root;
  Counters invalid_tags;
  std::size_t parts = 0;
  long represented_by_parts = 0;
  long party_wall_buildings = 0;  // buildings with Roof::party_ridge (find_party_walls)
  LandmarkStats landmarks;
  std::vector<Line> lines;  // the street network in the root frame (cells of the generalization)
  std::vector<Line> ground_lines;  // every line in the root frame (ground features); areas stay in `source`
  long landmark_tier = 0;   // buildings in the landmark tier (Building::landmark_tier)
  long sea_nodes_lowered = 0;  // ground nodes under the coastline's sea lowered to 0 (cut_sea)
  double read_ms = 0, repair_ms = 0, partition_ms = 0, ground_ms = 0;
  std::vector<std::string> warnings;  // e.g. a DEM that covers nothing of the input
  // the footprints' extent of the whole input (root frame), before --shard kept its share
  Box extent;
  // --shard: buildings without geometry whose cell holds no building with geometry (no leaf to join)
  std::vector<uint32_t> orphans;
  std::size_t shard_cells = 0;  // --shard: the grid cells of this share that hold buildings
  std::string share_digest;     // --shard: what the share's tiles are made from (manifest.h share_digest)
  // the trees of the whole input (plant_trees, before --shard kept its share), sorted by source id
  std::vector<Tree> trees;
  TreeStats tree_stats;
  double trees_ms = 0;
};
Result<Prepared> prepare(const TilerOptions& opt);

// One progress report of a run: the stage ("read" once the buildings are
// prepared, "tiles" per leaf, "levels" per generalized inner tile, "write" once
// the output is in place), its tiles done of total, the buildings in the
// leaves done so far of all buildings, and the seconds since the run and the
// stage started. Reports of one stage come in order of `done`.
struct ProgressEvent {
  const char* stage = "";
  std::size_t done = 0, total = 0;
  std::size_t buildings_done = 0, buildings_total = 0;
  double elapsed_s = 0, stage_elapsed_s = 0;
};
using Progress = std::function<void(const ProgressEvent&)>;

Result<RunOutcome> run_tiler(const TilerOptions& opt, const Progress& progress = {});

// `merian-tiler merge OUT SHARD_DIR...` (src/pipeline/merge.cpp, docs/tile-format.md
// "Shards"): the outputs of the N runs of one --shard i/N set as one tileset in
// OUT (written atomically like a run), report.json merged (counts summed,
// fallbacks and incomplete objects joined, the shards listed). Refused, with
// nothing written: shards of different options, inputs or counts, a missing or
// repeated share (mismatch), or a shard output that is incomplete (corrupt).
enum class MergeError { none, mismatch, corrupt, write, shrink };
struct MergeOutcome {
  MergeError error = MergeError::none;
  nlohmann::json report;
};
Result<MergeOutcome> merge_shards(const std::string& out, const std::vector<std::string>& shard_dirs, bool allow_shrink = false);

}  // namespace merian
