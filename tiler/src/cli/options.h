// The command line of merian-tiler: ONE option table (options.cpp,
// merian/option_table.h) that both the parser and --help read, so the two
// cannot drift (after tippecanoe).
#pragma once
#include <string>

#include "merian/option_table.h"
#include "merian/tiler.h"
#include "progress.h"

namespace merian {

struct CliArgs {
  TilerOptions tiler;
  bool help = false, version = false, quiet = false;
  ProgressMode progress = ProgressMode::automatic;  // --progress; --quiet is none
  std::string inspect;  // `merian-tiler inspect TILE.glb`
  // `merian-tiler replicate N IN OUT`: scale test data (replicate_osm)
  std::string replicate_in, replicate_out;
  ReplicateOptions replicate;
};

// Parses argv; on error returns a message (and the caller exits with
// kExitArgs).
Result<CliArgs> parse_args(int argc, char** argv);
std::string help_text();

}  // namespace merian
