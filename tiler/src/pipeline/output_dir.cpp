#include "output_dir.h"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "interrupt.h"
#include "manifest.h"

namespace fs = std::filesystem;

namespace merian {

namespace {

// "PATH: WHAT: strerror(errno)", for every failing system call.
std::string sys_error(const std::string& path, const char* what) {
  return path + ": " + what + ": " + std::strerror(errno);
}

// The staging name prefix of `target`: ".NAME.tmp-"; a run's own dir is
// PREFIX<pid>-XXXXXX, so a later run can tell whose it is.
std::string staging_prefix(const fs::path& target) { return "." + target.filename().string() + ".tmp-"; }

// Removes the staging dirs of `target` whose run is gone (killed with -9, or
// a machine crash): the pid in the name no longer exists. A pid reused by
// an unrelated process keeps its dir until that process ends; dirs of runs
// still alive are never touched. Returns one warning per dir removed.
std::vector<std::string> remove_stale_staging(const fs::path& target) {
  std::vector<std::string> removed;
  const std::string prefix = staging_prefix(target);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(target.parent_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const auto dash = rest.find('-');
    if (dash == 0 || dash == std::string::npos || rest.find_first_not_of("0123456789") != dash) continue;
    const long pid = std::stol(rest.substr(0, dash));
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    std::error_code rm;
    fs::remove_all(e.path(), rm);
    removed.push_back("removed the stale staging dir " + e.path().string() + " (its run, pid " + std::to_string(pid) +
                      ", is gone)" + (rm ? ": " + rm.message() : ""));
  }
  return removed;
}

Result<bool> fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return Result<bool>::failure(sys_error(path, "open for fsync"));
  const bool ok = ::fsync(fd) == 0;
  const std::string err = ok ? "" : sys_error(path, "fsync");
  ::close(fd);
  return ok ? Result<bool>::success(true) : Result<bool>::failure(err);
}

// Every directory entry below `dir` and `dir` itself reach the disk before
// the rename makes them visible (files were fsynced when written).
Result<bool> fsync_tree(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.is_directory())
      if (auto r = fsync_path(e.path().string(), O_RDONLY | O_DIRECTORY); !r.ok()) return r;
  if (ec) return Result<bool>::failure(dir + ": " + ec.message());
  return fsync_path(dir, O_RDONLY | O_DIRECTORY);
}

void discard(const std::string& staging) {
  if (staging.empty()) return;
  std::lock_guard lock(interrupt_mutex());
  if (interrupt_staging() == staging) interrupt_staging().clear();
  std::error_code ec;
  fs::remove_all(staging, ec);
}

}  // namespace

Result<OutputDir> OutputDir::begin(const std::string& target) {
  std::error_code ec;
  fs::path t = fs::absolute(target, ec);
  // -o as a symlink (release switching): the link stays a link; the
  // directory it points to is what gets replaced, staged beside it
  if (fs::is_symlink(t, ec)) t = fs::weakly_canonical(t, ec);
  if (fs::exists(t, ec)) {
    if (!fs::is_directory(t, ec)) return Result<OutputDir>::failure(target + ": exists and is not a directory");
    if (!fs::is_empty(t, ec) && !fs::exists(t / "tileset.json", ec))
      return Result<OutputDir>::failure(target + ": refusing to replace a non-empty directory without tileset.json");
  }
  fs::create_directories(t.parent_path(), ec);
  if (ec) return Result<OutputDir>::failure(t.parent_path().string() + ": cannot create it: " + ec.message());
  std::vector<std::string> removed = remove_stale_staging(t);
  std::string tmpl = (t.parent_path() / (staging_prefix(t) + std::to_string(::getpid()) + "-XXXXXX")).string();
  if (!mkdtemp(tmpl.data())) return Result<OutputDir>::failure(sys_error(tmpl, "cannot create the staging directory"));
  OutputDir d;
  d.target_ = t.string();
  d.staging_ = tmpl;
  {
    std::lock_guard lock(interrupt_mutex());
    interrupt_staging() = d.staging_;
  }
  // mkdtemp makes it 0700; a tileset is meant to be served
  fs::permissions(d.staging_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec, ec);
  auto r = Result<OutputDir>::success(std::move(d));
  r.warnings = std::move(removed);
  return r;
}

OutputDir::OutputDir(OutputDir&& o) noexcept
    : target_(std::move(o.target_)), staging_(std::move(o.staging_)), committed_(o.committed_), hashes_(std::move(o.hashes_)) {
  o.committed_ = true;
}

OutputDir& OutputDir::operator=(OutputDir&& o) noexcept {
  if (this != &o) {
    if (!committed_) discard(staging_);
    target_ = std::move(o.target_), staging_ = std::move(o.staging_), committed_ = o.committed_;
    hashes_ = std::move(o.hashes_);
    o.committed_ = true;
  }
  return *this;
}

OutputDir::~OutputDir() {
  if (!committed_) discard(staging_);
}

Result<bool> OutputDir::write(const std::string& rel, const void* data, std::size_t n) {
  const fs::path p = fs::path(staging_) / rel;
  const std::string path = p.string();
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) return Result<bool>::failure(p.parent_path().string() + ": cannot create it: " + ec.message());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Result<bool>::failure(sys_error(path, "open"));
  const char* c = static_cast<const char*>(data);
  for (std::size_t done = 0; done < n;) {
    const ssize_t k = ::write(fd, c + done, n - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      const std::string err = sys_error(path, "write");
      ::close(fd);
      return Result<bool>::failure(err);
    }
    done += static_cast<std::size_t>(k);
  }
  // on disk before the rename publishes it (a crash after the swap must not
  // leave a tileset with empty tiles)
  if (::fsync(fd) != 0) {
    const std::string err = sys_error(path, "fsync");
    ::close(fd);
    return Result<bool>::failure(err);
  }
  if (::close(fd) != 0) return Result<bool>::failure(sys_error(path, "close"));
  hashes_[rel] = sha256_hex(data, n);
  return Result<bool>::success(true);
}

Result<bool> OutputDir::commit() {
  if (auto s = fsync_tree(staging_); !s.ok()) return s;
  std::error_code ec;
  {
    std::lock_guard lock(interrupt_mutex());
    if (fs::exists(target_, ec)) {
      if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0)
        return Result<bool>::failure(sys_error(target_, "cannot swap in the new output (renameat2 RENAME_EXCHANGE)"));
    } else if (std::rename(staging_.c_str(), target_.c_str()) != 0) {
      return Result<bool>::failure(sys_error(target_, "cannot move the new output into place"));
    }
    // the staging path now holds the previous output (or nothing): a
    // signal from here on removes it and exits kExitOk (interrupt.h)
    interrupt_published() = target_;
    committed_ = true;
  }
  const std::string parent = fs::path(target_).parent_path().string();
  auto synced = fsync_path(parent, O_RDONLY | O_DIRECTORY);
  {
    std::lock_guard lock(interrupt_mutex());
    fs::remove_all(staging_, ec);  // the previous output, if any
    interrupt_staging().clear();
  }
  if (!synced.ok()) return Result<bool>::failure("the new output is in place, but " + synced.errors.front());
  return Result<bool>::success(true);
}

}  // namespace merian
