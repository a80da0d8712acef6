#include "http/paths.h"

#include <algorithm>
#include <cctype>
#include <system_error>

#include <fcntl.h>
#include <linux/openat2.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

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

namespace {

// The decoded relative path checked segment by segment: empty ones (from '//' or
// a leading '/') are skipped, so an "absolute" remainder stays relative to the
// root; '.' and '..' are refused outright rather than normalised, since no client
// of ours sends them. Returns the reason, empty when fine.
std::string clean_relative(std::string_view rel, std::string& out) {
  if (rel.find('\0') != std::string_view::npos) return "NUL in path";
  if (rel.find('\\') != std::string_view::npos) return "backslash in path";
  out.clear();
  size_t start = 0;
  while (start <= rel.size()) {
    size_t end = rel.find('/', start);
    if (end == std::string_view::npos) end = rel.size();
    std::string_view seg = rel.substr(start, end - start);
    if (seg == "." || seg == "..") return "path traversal ('" + std::string(seg) + "' segment)";
    if (!seg.empty()) {
      if (!out.empty()) out += '/';
      out += seg;
    }
    start = end + 1;
  }
  return {};
}

// A refusal of either kind of answer (Resolved, Opened).
template <class T>
T refused(int status, std::string why) {
  T out;
  out.status = status;
  out.reason = std::move(why);
  return out;
}

}  // namespace

Resolved resolve_under(const fs::path& root, std::string_view rel, bool index) {
  Resolved out;
  auto bad = refused<Resolved>;
  std::string clean;
  if (auto why = clean_relative(rel, clean); !why.empty()) return bad(400, why);
  fs::path joined = clean.empty() ? root : root / clean;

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

Opened open_under(int root_fd, const fs::path& root, std::string_view rel, bool index) {
  Opened out;
  auto bad = refused<Opened>;
  std::string clean;
  if (auto why = clean_relative(rel, clean); !why.empty()) return bad(400, why);

  auto finish = [&](int fd, const struct stat* known, std::string_view path) {
    auto owned = std::make_shared<const Fd>(fd);
    struct stat st {};
    if (known) st = *known;
    else if (fstat(fd, &st) != 0) return bad(404, "cannot stat");
    if (!S_ISREG(st.st_mode)) return bad(404, "not a regular file");
    out.fd = std::move(owned);
    out.size = static_cast<uint64_t>(st.st_size);
    out.mtime_ns = static_cast<int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
    auto slash = path.rfind('/');
    out.name.assign(slash == std::string_view::npos ? path : path.substr(slash + 1));
    return out;
  };
  auto beneath = [&](const std::string& path) {
    open_how how{};
    how.flags = O_RDONLY | O_CLOEXEC | O_NONBLOCK;
    how.resolve = RESOLVE_BENEATH | RESOLVE_NO_MAGICLINKS;
    return static_cast<int>(syscall(SYS_openat2, root_fd, path.empty() ? "." : path.c_str(), &how, sizeof how));
  };

  if (root_fd >= 0) {
    int fd = beneath(clean);
    if (fd >= 0) {
      struct stat st {};
      if (fstat(fd, &st) != 0) {
        ::close(fd);
        return bad(404, "cannot stat");
      }
      if (!S_ISDIR(st.st_mode)) return finish(fd, &st, clean);
      ::close(fd);
      if (!index) return bad(404, "is a directory");
      std::string page = clean.empty() ? "index.html" : clean + "/index.html";
      fd = beneath(page);
      if (fd >= 0) return finish(fd, nullptr, page);
      if (errno == ENOENT || errno == ENOTDIR) return bad(404, "is a directory");
    } else if (errno == ENOENT || errno == ENOTDIR || errno == ENAMETOOLONG) {
      return bad(404, "no such file");
    }
    // EXDEV/ELOOP (a symlink leaving the root, or an absolute one), ENOSYS: the
    // canonical-path rules decide.
  }
  Resolved r = resolve_under(root, rel, index);
  if (!r.ok()) return bad(r.status, r.reason);
  int fd = ::open(r.path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOFOLLOW);
  if (fd < 0) return bad(404, "cannot open");
  return finish(fd, nullptr, r.path.native());
}

}  // namespace merian::server
