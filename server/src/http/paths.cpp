#include "http/paths.h"

#include <algorithm>
#include <cctype>
#include <system_error>

namespace fs = std::filesystem;

namespace merian::server {

std::string check_raw_target(std::string_view raw) {
  if (raw.find('\\') != std::string_view::npos) return "backslash in path";
  for (size_t i = 0; i + 2 < raw.size(); ++i) {
    if (raw[i] != '%') continue;
    char a = raw[i + 1], b = static_cast<char>(std::tolower(static_cast<unsigned char>(raw[i + 2])));
    if (a == '2' && b == 'f') return "encoded '/' in path";
    if (a == '5' && b == 'c') return "encoded '\\' in path";
    if (a == '0' && b == '0') return "encoded NUL in path";
  }
  return {};
}

bool is_within(const fs::path& root, const fs::path& p) {
  auto [r, q] = std::mismatch(root.begin(), root.end(), p.begin(), p.end());
  return r == root.end();
}

Resolved resolve_under(const fs::path& root, std::string_view rel, bool index) {
  Resolved out;
  auto bad = [&](int status, std::string why) {
    out.status = status;
    out.reason = std::move(why);
    return out;
  };
  if (rel.find('\0') != std::string_view::npos) return bad(400, "NUL in path");
  if (rel.find('\\') != std::string_view::npos) return bad(400, "backslash in path");

  // Segment by segment: empty ones (from '//' or a leading '/') are skipped, so an
  // "absolute" remainder stays relative to the root; '.' and '..' are refused
  // outright rather than normalised, since no client of ours sends them.
  fs::path joined = root;
  size_t start = 0;
  while (start <= rel.size()) {
    size_t end = rel.find('/', start);
    if (end == std::string_view::npos) end = rel.size();
    std::string_view seg = rel.substr(start, end - start);
    if (seg == "." || seg == "..") return bad(400, "path traversal ('" + std::string(seg) + "' segment)");
    if (!seg.empty()) joined /= std::string(seg);
    start = end + 1;
  }

  std::error_code ec;
  fs::path real = fs::canonical(joined, ec);  // resolves every symlink; fails if missing
  if (ec) return bad(404, "no such file");
  if (!is_within(root, real)) return bad(404, "outside the served root");
  if (fs::is_directory(real, ec)) {
    if (!index) return bad(404, "is a directory");
    real = fs::canonical(real / "index.html", ec);
    if (ec) return bad(404, "is a directory");
    if (!is_within(root, real)) return bad(404, "outside the served root");
  }
  if (!fs::is_regular_file(real, ec)) return bad(404, "not a regular file");
  out.path = real;
  return out;
}

}  // namespace merian::server
