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
  std::string output;  // directory; replaced atomically at the end
  RepairOptions repair;
  HeightOptions heights;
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

// Progress callback: (stage, done, total).
using Progress = std::function<void(const char*, std::size_t, std::size_t)>;

Result<RunOutcome> run_tiler(const TilerOptions& opt, const Progress& progress = {});

}  // namespace merian
