// The command line of merian-tiler: ONE option table (options.cpp,
// merian/option_table.h) that both the parser and --help read, so the two
// cannot drift (after tippecanoe).
#pragma once
#include <string>

#include "merian/option_table.h"
#include "merian/tiler.h"
#include "progress.h"

namespace merian {

// The command line's defaults: TilerOptions' own, except that generalized levels are
// on (docs/tile-format.md "Levels"; --no-generalize turns them off), so that a view of
// the whole city draws something. Library callers choose with GeneralizeOptions::enabled.
inline TilerOptions cli_tiler_defaults() {
  TilerOptions t;
  t.generalize.enabled = true;
  return t;
}

struct CliArgs {
  TilerOptions tiler = cli_tiler_defaults();
  bool help = false, version = false, quiet = false;
  ProgressMode progress = ProgressMode::automatic;  // --progress; --quiet is none
  std::string inspect;  // `merian-tiler inspect TILE.glb`
  // `merian-tiler replicate N IN OUT`: scale test data (replicate_osm)
  std::string replicate_in, replicate_out;
  ReplicateOptions replicate;
  // `merian-tiler merge OUT SHARD_DIR...`: the --shard outputs joined (merge_shards)
  std::string merge_out;
  std::vector<std::string> merge_shards;
};

// Parses argv; on error returns a message (and the caller exits with
// kExitArgs).
Result<CliArgs> parse_args(int argc, char** argv);
std::string help_text();

}  // namespace merian
