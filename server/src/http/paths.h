// Mapping a URL path onto a file below a served root without ever leaving it.
// Two layers: the request target is checked as sent (encoded '/', '\' and NUL
// are refused before decoding could turn them into separators), then the decoded
// relative path is split into segments ('..' refused) and the joined file's real
// path (symlinks resolved) must still lie below the root's real path.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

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

// True when `p` equals `root` or lies below it, compared component-wise (so that
// /srv/a does not contain /srv/ab).
bool is_within(const std::filesystem::path& root, const std::filesystem::path& p);

}  // namespace merian::server
