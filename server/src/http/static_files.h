// Static files below a served root: MIME type, strong ETag from size + mtime,
// If-None-Match → 304, Cache-Control per root, gzip for text-like types when the
// client accepts it (a bounded cache keeps compressed copies keyed by ETag).
#pragma once
#include <cstddef>
#include <filesystem>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>

#include <httplib.h>

namespace merian::server {

struct StaticRoot {
  std::string name;             // for logs and /healthz
  std::filesystem::path dir;    // canonical
  bool index = false;           // a directory serves its index.html
  std::string cache_control;    // for every file of the root...
  std::string tile_cache_control;  // ...except tile content (.glb, .b3dm, .subtree), when set
};

class StaticFiles {
 public:
  explicit StaticFiles(size_t gzip_cache_bytes = 64u << 20) : gzip_budget_(gzip_cache_bytes) {}

  // `rel` is the decoded path below the root's URL prefix.
  void serve(const httplib::Request& req, httplib::Response& res, const StaticRoot& root,
             std::string_view rel);

 private:
  std::shared_ptr<const std::string> gzipped(const std::string& key, const std::string& body);

  struct Entry {
    std::shared_ptr<const std::string> data;
    std::list<std::string>::iterator lru;
  };
  std::mutex mutex_;
  std::unordered_map<std::string, Entry> cache_;
  std::list<std::string> lru_;  // front = most recent
  size_t gzip_bytes_ = 0;
  size_t gzip_budget_;
};

}  // namespace merian::server
