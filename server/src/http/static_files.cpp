#include "http/static_files.h"

#include <chrono>
#include <unordered_map>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "http/http_util.h"
#include "http/mime.h"
#include "http/paths.h"

namespace fs = std::filesystem;

namespace merian::server {
namespace {

bool is_tile_content(std::string_view name) {
  auto ext = extension_of(name);
  return ext == ".glb" || ext == ".b3dm" || ext == ".subtree";
}

std::shared_ptr<const std::string> read_all(int fd, uint64_t size) {
  auto s = std::make_shared<std::string>(size, '\0');
  uint64_t done = 0;
  while (done < size) {
    ssize_t n = pread(fd, s->data() + done, size - done, static_cast<off_t>(done));
    if (n <= 0) return nullptr;
    done += static_cast<uint64_t>(n);
  }
  return s;
}

// Below this, gzip's header costs more than it saves; above this a file is
// streamed as it is rather than read whole to be compressed.
constexpr uint64_t kMinGzipBytes = 256;
constexpr uint64_t kMaxGzipBytes = 16u << 20;

// Open descriptors of recently served files, per I/O thread (no lock), kept for at
// most kOpenCacheTtl (as nginx's open_file_cache does): a hit costs one fstat(2)
// instead of openat2 + fstat + close. A file rewritten in place shows its new
// size and mtime at once; one replaced by rename or deleted is seen within the TTL
// (a deleted one at once: its link count is 0).
constexpr auto kOpenCacheTtl = std::chrono::seconds(1);
constexpr size_t kOpenCacheEntries = 4096;

struct CachedOpen {
  Opened opened;
  std::chrono::steady_clock::time_point expires;
};

Opened open_cached(const StaticRoot& root, std::string_view rel) {
  thread_local std::unordered_map<std::string, CachedOpen> cache;
  auto now = std::chrono::steady_clock::now();
  std::string key = root.dir.native();
  key += root.index ? "\n1\n" : "\n0\n";
  key += rel;
  if (auto it = cache.find(key); it != cache.end()) {
    struct stat st {};
    if (now < it->second.expires && fstat(it->second.opened.fd->get(), &st) == 0 && st.st_nlink > 0 &&
        S_ISREG(st.st_mode)) {
      Opened o = it->second.opened;
      o.size = static_cast<uint64_t>(st.st_size);
      o.mtime_ns = static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
      return o;
    }
    cache.erase(it);
  }
  Opened o = open_under(root.dir_fd ? root.dir_fd->get() : -1, root.dir, rel, root.index);
  if (o.ok()) {
    if (cache.size() >= kOpenCacheEntries) cache.clear();
    cache.emplace(std::move(key), CachedOpen{o, now + kOpenCacheTtl});
  }
  return o;
}

}  // namespace

void open_root(StaticRoot& root) {
  int fd = ::open(root.dir.c_str(), O_PATH | O_DIRECTORY | O_CLOEXEC);
  root.dir_fd = std::make_shared<const Fd>(fd);
}

Response StaticFiles::serve(const Request& req, const StaticRoot& root, std::string_view rel) {
  Opened f = open_cached(root, rel);
  if (!f.ok()) return error_response(f.status, f.reason + ": " + req.path);

  const MimeType& mime = mime_for(f.name);
  const std::string* range = req.header("range");
  const std::string* accept = req.header("accept-encoding");
  bool gz = mime.compressible && f.size >= kMinGzipBytes && f.size <= kMaxGzipBytes && !range && accept &&
            accepts_gzip(*accept);
  // Strong validator per representation: the gzip variant has its own (RFC 9110 §8.8.3).
  std::string tag = hex64(f.size) + "-" + hex64(static_cast<uint64_t>(f.mtime_ns));
  std::string etag = "\"" + tag + (gz ? "-gz" : "") + "\"";

  Response res;
  res.set_header("ETag", etag);
  res.set_header("Cache-Control",
                 is_tile_content(f.name) && !root.tile_cache_control.empty() ? root.tile_cache_control
                                                                             : root.cache_control);
  if (mime.compressible) res.set_header("Vary", "Accept-Encoding");
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("Accept-Ranges", "bytes");

  if (auto inm = req.header("if-none-match"); inm && etag_matches(*inm, etag)) {
    res.status = 304;
    return res;
  }
  res.set_header("Content-Type", mime.type);
  if (gz) {
    std::string key = f.name + "\n" + root.dir.string() + "\n" + req.path + "\n" + etag;
    auto packed = gzip_.get(key);
    if (packed) {
      gzip_hits_.fetch_add(1, std::memory_order_relaxed);
    } else {
      gzip_misses_.fetch_add(1, std::memory_order_relaxed);
      if (auto body = read_all(f.fd->get(), f.size)) {
        if (auto z = gzip(*body)) {
          packed = std::make_shared<const std::string>(std::move(*z));
          gzip_.put(key, packed);
        }
      }
    }
    if (packed) {
      res.set_header("Content-Encoding", "gzip");
      res.body = std::move(packed);
      return res;
    }
    // zlib failed: send it as it is, under the identity validator.
    res.set_header("ETag", "\"" + tag + "\"");
  }
  res.file = f.fd;
  res.file_offset = 0;
  res.file_length = f.size;
  if (range) {
    // If-Range with another validator: the whole, current representation (§13.1.5).
    const std::string* if_range = req.header("if-range");
    if (!if_range || *if_range == etag) {
      ByteRange r = parse_range(*range, f.size);
      if (r.kind == ByteRange::kUnsatisfiable) {
        Response e = error_response(416, "range '" + *range + "' lies outside the " + std::to_string(f.size) + " bytes of " + req.path);
        e.set_header("Content-Range", "bytes */" + std::to_string(f.size));
        e.set_header("Accept-Ranges", "bytes");
        return e;
      }
      if (r.kind == ByteRange::kSatisfiable) {
        res.status = 206;
        res.file_offset = r.first;
        res.file_length = r.last - r.first + 1;
        res.set_header("Content-Range", "bytes " + std::to_string(r.first) + "-" + std::to_string(r.last) + "/" +
                                            std::to_string(f.size));
      }
    }
  }
  return res;
}

}  // namespace merian::server
