// Static files below a served root: MIME type, strong ETag from size + mtime,
// If-None-Match → 304, single byte ranges → 206 / 416 (RFC 9110 §14),
// Cache-Control per root, gzip for text-like types when the client accepts it (a
// bounded cache keeps compressed copies keyed by ETag). Bodies are streamed from
// the open file by the server core; only files to be gzipped are read.
#pragma once
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "http/byte_lru.h"
#include "http/message.h"

namespace merian::server {

struct StaticRoot {
  std::string name;             // for logs and /healthz
  std::filesystem::path dir;    // canonical
  bool index = false;           // a directory serves its index.html
  std::string cache_control;    // for every file of the root...
  std::string tile_cache_control;  // ...except tile content (.glb, .b3dm, .subtree), when set
  std::shared_ptr<const Fd> dir_fd;  // the directory, opened once (open_under)
};

// Opens `root.dir` for `root.dir_fd`.
void open_root(StaticRoot& root);

class StaticFiles {
 public:
  explicit StaticFiles(size_t gzip_cache_bytes = 64u << 20) : gzip_(gzip_cache_bytes) {}

  // `rel` is the decoded path below the root's URL prefix.
  Response serve(const Request& req, const StaticRoot& root, std::string_view rel);

  uint64_t gzip_hits() const { return gzip_hits_.load(); }
  uint64_t gzip_misses() const { return gzip_misses_.load(); }

 private:
  ByteLru gzip_;
  std::atomic<uint64_t> gzip_hits_{0}, gzip_misses_{0};
};

}  // namespace merian::server
