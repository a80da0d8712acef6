// Mapping a URL path onto a file below a served root without ever leaving it.
// Two layers: the request target is checked as sent (encoded '/', '\' and NUL
// are refused before decoding could turn them into separators), then the decoded
// relative path is split into segments ('..' refused) and the joined file's real
// path (symlinks resolved) must still lie below the root's real path.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "http/message.h"

namespace merian::server {

struct Resolved {
  std::filesystem::path path;  // canonical, below the root; valid when status == 200
  int status = 200;            // 200, 400 (malformed path) or 404 (missing or outside)
  std::string reason;
  bool ok() const { return status == 200; }
};

// Checks the raw request target (path part, still percent-encoded) for encodings
// that could smuggle separators or NUL past the decoder: %2f, %5c, %00, and a
// literal backslash. Empty when fine, else the reason.
std::string check_raw_target(std::string_view raw_path);

// `root` must be canonical (std::filesystem::canonical). `rel` is the decoded path
// below the route prefix, e.g. "tiles/0/0/0.glb". Directories resolve to their
// index.html when `index` is set.
Resolved resolve_under(const std::filesystem::path& root, std::string_view rel, bool index = false);

// The same rules, and the file opened: the kernel resolves `rel` below the root's
// descriptor with openat2(RESOLVE_BENEATH), one system call that cannot escape
// the root, even through a symlink swapped in meanwhile. Where it refuses
// (absolute symlinks, an older kernel) resolve_under decides, then the file is
// opened by its real path.
struct Opened {
  std::shared_ptr<const Fd> fd;  // valid when status == 200
  uint64_t size = 0;
  int64_t mtime_ns = 0;
  std::string name;  // the file's name (its extension gives the type)
  int status = 200;
  std::string reason;
  bool ok() const { return status == 200; }
};
Opened open_under(int root_fd, const std::filesystem::path& root, std::string_view rel, bool index = false);

// True when `p` equals `root` or lies below it, compared component-wise (so that
// /srv/a does not contain /srv/ab).
bool is_within(const std::filesystem::path& root, const std::filesystem::path& p);

}  // namespace merian::server
