// The exit codes of every merian program, one numbering (after tippecanoe's
// errors.hpp): one code per failure class, clear of 124–127 and 137, which
// timeout(1) and the shell use. Each program's --help lists the ones it uses
// (option_table.h exit_codes_text); docs/server.md and tiler/README.md too.
#pragma once

namespace merian {

enum ExitCode : int {
  kExitOk = 0,
  kExitArgs = 101,     // bad command line (every program)
  kExitConfig = 102,   // merian-server: unreadable or invalid config file
  kExitPaths = 103,    // merian-server: a served directory is missing or not a directory
  kExitListen = 104,   // merian-server: cannot bind host:port
  kExitRead = 105,     // merian-tiler: an input could not be opened or parsed
  kExitEncode = 110,   // merian-tiler: a tile could not be encoded
  kExitShardMismatch = 111,  // merian-tiler merge: shards of different options or inputs, or not one complete set
  kExitShardCorrupt = 112,   // merian-tiler merge: a shard's output is missing a file or is truncated
  kExitWrite = 120,    // merian-tiler: the output could not be written
  kExitInspect = 121,  // merian-tiler inspect: the tile does not decode
  kExitShrink = 122,   // merian-tiler: the result is empty or far smaller than the output it would replace
  kExitInterrupted = 123,  // merian-tiler: stopped by SIGTERM/SIGINT; the staging dir was removed
};

}  // namespace merian
