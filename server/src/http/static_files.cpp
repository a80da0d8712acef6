#include "http/static_files.h"

#include <fstream>
#include <sstream>
#include <system_error>

#include "http/http_util.h"
#include "http/mime.h"
#include "http/paths.h"

namespace fs = std::filesystem;

namespace merian::server {
namespace {

bool is_tile_content(const fs::path& p) {
  auto ext = p.extension();
  return ext == ".glb" || ext == ".b3dm" || ext == ".subtree";
}

std::shared_ptr<const std::string> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return nullptr;
  auto s = std::make_shared<std::string>();
  in.seekg(0, std::ios::end);
  auto size = in.tellg();
  if (size < 0) return nullptr;
  s->resize(static_cast<size_t>(size));
  in.seekg(0);
  in.read(s->data(), size);
  if (!in) return nullptr;
  return s;
}

// Below this, gzip's header costs more than it saves.
constexpr uintmax_t kMinGzipBytes = 256;

}  // namespace

void StaticFiles::serve(const httplib::Request& req, httplib::Response& res, const StaticRoot& root,
                        std::string_view rel) {
  Resolved r = resolve_under(root.dir, rel, root.index);
  if (!r.ok()) {
    send_error(res, r.status, r.reason + ": " + std::string(req.path));
    return;
  }
  std::error_code ec;
  uintmax_t size = fs::file_size(r.path, ec);
  auto mtime = fs::last_write_time(r.path, ec);
  if (ec) {
    send_error(res, 404, "cannot stat: " + req.path);
    return;
  }
  MimeType mime = mime_for(r.path);
  bool gz = mime.compressible && size >= kMinGzipBytes && !req.has_header("Range") &&
            accepts_gzip(req.get_header_value("Accept-Encoding"));
  // Strong validator per representation: the gzip variant has its own (RFC 9110 §8.8.3).
  std::string tag = hex64(size) + "-" + hex64(static_cast<uint64_t>(mtime.time_since_epoch().count()));
  std::string etag = "\"" + tag + (gz ? "-gz" : "") + "\"";

  res.set_header("ETag", etag);
  res.set_header("Cache-Control",
                 is_tile_content(r.path) && !root.tile_cache_control.empty() ? root.tile_cache_control
                                                                             : root.cache_control);
  if (mime.compressible) res.set_header("Vary", "Accept-Encoding");
  res.set_header("X-Content-Type-Options", "nosniff");

  if (req.has_header("If-None-Match") && etag_matches(req.get_header_value("If-None-Match"), etag)) {
    res.status = 304;
    return;
  }
  auto body = read_file(r.path);
  if (!body) {
    send_error(res, 404, "cannot read: " + req.path);
    return;
  }
  if (gz) {
    auto packed = gzipped(r.path.string() + "\n" + etag, *body);
    if (packed) {
      res.set_header("Content-Encoding", "gzip");
      send_bytes(res, 200, packed, mime.type);
      return;
    }
    // zlib failed: send it as it is, under the identity validator.
    res.set_header("ETag", "\"" + tag + "\"");
  }
  send_bytes(res, 200, body, mime.type);
}

std::shared_ptr<const std::string> StaticFiles::gzipped(const std::string& key, const std::string& body) {
  {
    std::lock_guard lock(mutex_);
    auto it = cache_.find(key);
    if (it != cache_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second.lru);
      return it->second.data;
    }
  }
  auto packed = gzip(body);  // outside the lock: compression may take milliseconds
  if (!packed) return nullptr;
  auto data = std::make_shared<const std::string>(std::move(*packed));
  std::lock_guard lock(mutex_);
  if (cache_.count(key) || data->size() > gzip_budget_) return data;
  lru_.push_front(key);
  cache_[key] = Entry{data, lru_.begin()};
  gzip_bytes_ += data->size();
  while (gzip_bytes_ > gzip_budget_ && !lru_.empty()) {
    auto victim = cache_.find(lru_.back());
    gzip_bytes_ -= victim->second.data->size();
    cache_.erase(victim);
    lru_.pop_back();
  }
  return data;
}

}  // namespace merian::server
