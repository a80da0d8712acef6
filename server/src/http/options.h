// merian-server options: one table (options.cpp, merian/option_table.h) read by the command-line parser,
// the config/server.json reader and --help, so the three cannot drift apart.
// Precedence: built-in defaults < config file < command line.
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "merian/exit_codes.h"
#include "merian/result.h"

namespace merian::server {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0 = an ephemeral port, printed on the listening line
  std::vector<std::pair<std::string, std::filesystem::path>> tilesets;  // name, dir
  std::vector<std::pair<std::string, std::filesystem::path>> mounts;    // /prefix, dir
  std::filesystem::path root;  // repository root; relative defaults resolve against it
  std::filesystem::path config;
  std::filesystem::path client_dir = "client";
  std::filesystem::path shaders_dir = "shaders";
  std::filesystem::path styles_dir = "config/styles";
  std::filesystem::path draco_dir = "node_modules/draco3d";
  int threads = 0;  // I/O threads (event loops); 0 = one per core
  int header_timeout_ms = 10000;      // a request head must arrive within this
  int keep_alive_timeout_ms = 60000;  // an idle connection is closed after this
  int send_timeout_ms = 30000;        // a response making no progress is dropped after this
  int max_connections = 16384;
  std::string default_style;  // empty: "default" if present, else the first by name
  int thumbnail_default_size = 512;
  int thumbnail_min_size = 16;
  int thumbnail_max_size = 2048;
  long long thumbnail_max_pixels = 2048LL * 1024;
  double thumbnail_max_sse = 16;
  int thumbnail_concurrency = 0;  // renders at once; 0 = the number of cores
  int thumbnail_queue = 32;       // requests waiting for a render slot before 503
  int thumbnail_cache_mb = 64;    // rendered PNGs kept by canonical request
  int tiles_max_age = 3600;
  int thumbnail_max_age = 60;
  bool access_log = false;
  bool help = false;
  bool version = false;
};

// Parses argv[1..]. `exe` locates the repository root when --root is not given;
// `cwd` anchors relative paths given on the command line. Relative paths in the
// config file and the defaults resolve against the root.
Result<ServerOptions> parse_options(const std::vector<std::string>& args,
                                    const std::filesystem::path& exe,
                                    const std::filesystem::path& cwd,
                                    ExitCode* failure_code = nullptr);

// --help text, generated from the option table.
std::string usage_text();

// The nearest ancestor of `start` (or start itself) that looks like the merian
// repository (has client/, shaders/ and config/); empty if none.
std::filesystem::path find_repo_root(const std::filesystem::path& start);

bool valid_tileset_name(const std::string& name);
bool valid_mount_prefix(const std::string& prefix);

}  // namespace merian::server
