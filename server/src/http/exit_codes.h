// Named exit codes of merian-server (after tippecanoe's errors.hpp): distinct per
// failure class, clear of 124–127 and 137, which timeout(1) and the shell use.
#pragma once

namespace merian::server {

enum ExitCode : int {
  kExitOk = 0,
  kExitArgs = 101,    // bad command line
  kExitConfig = 102,  // unreadable or invalid config/server.json
  kExitPaths = 103,   // a served directory is missing or not a directory
  kExitListen = 104,  // cannot bind host:port
};

}  // namespace merian::server
