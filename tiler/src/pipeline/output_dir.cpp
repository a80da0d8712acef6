#include "output_dir.h"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace merian {

Result<OutputDir> OutputDir::begin(const std::string& target) {
  std::error_code ec;
  const fs::path t = fs::absolute(target, ec);
  if (fs::exists(t, ec)) {
    if (!fs::is_directory(t, ec)) return Result<OutputDir>::failure(target + ": exists and is not a directory");
    if (!fs::is_empty(t, ec) && !fs::exists(t / "tileset.json", ec))
      return Result<OutputDir>::failure(target + ": refusing to replace a non-empty directory without tileset.json");
  }
  fs::create_directories(t.parent_path(), ec);
  std::string tmpl = (t.parent_path() / ("." + t.filename().string() + ".tmp-XXXXXX")).string();
  if (!mkdtemp(tmpl.data())) return Result<OutputDir>::failure(target + ": cannot create a staging directory beside it");
  OutputDir d;
  d.target_ = t.string();
  d.staging_ = tmpl;
  // mkdtemp makes it 0700; a tileset is meant to be served
  fs::permissions(d.staging_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec, ec);
  return Result<OutputDir>::success(std::move(d));
}

OutputDir::OutputDir(OutputDir&& o) noexcept
    : target_(std::move(o.target_)), staging_(std::move(o.staging_)), committed_(o.committed_) {
  o.committed_ = true;
}

OutputDir& OutputDir::operator=(OutputDir&& o) noexcept {
  if (this != &o) {
    if (!committed_ && !staging_.empty()) {
      std::error_code ec;
      fs::remove_all(staging_, ec);
    }
    target_ = std::move(o.target_), staging_ = std::move(o.staging_), committed_ = o.committed_;
    o.committed_ = true;
  }
  return *this;
}

OutputDir::~OutputDir() {
  if (!committed_ && !staging_.empty()) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

Result<bool> OutputDir::write(const std::string& rel, const void* data, std::size_t n) const {
  const fs::path p = fs::path(staging_) / rel;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  std::ofstream out(p, std::ios::binary);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
  out.close();
  if (!out) return Result<bool>::failure(p.string() + ": write failed");
  return Result<bool>::success(true);
}

Result<bool> OutputDir::commit() {
  std::error_code ec;
  if (fs::exists(target_, ec)) {
    if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0)
      return Result<bool>::failure(target_ + ": cannot swap in the new output");
    fs::remove_all(staging_, ec);  // now holds the previous output
  } else if (std::rename(staging_.c_str(), target_.c_str()) != 0) {
    return Result<bool>::failure(target_ + ": cannot move the new output into place");
  }
  committed_ = true;
  return Result<bool>::success(true);
}

}  // namespace merian
