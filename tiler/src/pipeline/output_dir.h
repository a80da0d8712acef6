// Atomic output directory: everything is written into a fresh sibling
// directory, then swapped in with one rename (renameat2 RENAME_EXCHANGE when
// the target exists), so readers see the old tileset or the new one, never a
// mix.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "merian/result.h"

namespace merian {

class OutputDir {
 public:
  // Creates the staging directory beside `target`. Fails if `target` exists
  // and is neither empty nor a previous merian output (has tileset.json).
  static Result<OutputDir> begin(const std::string& target);
  OutputDir(OutputDir&&) noexcept;
  OutputDir& operator=(OutputDir&&) noexcept;
  ~OutputDir();  // removes the staging directory unless committed

  // Writes `rel` (e.g. "tiles/0/0/0.glb") under the staging directory and
  // notes its SHA-256 for manifest.json.
  Result<bool> write(const std::string& rel, const void* data, std::size_t n);
  Result<bool> write(const std::string& rel, const std::string& text) {
    return write(rel, text.data(), text.size());
  }
  Result<bool> commit();
  const std::string& staging() const { return staging_; }
  // Notes a file placed under the staging directory by other means (a hard link).
  void note(const std::string& rel, std::string sha256) { hashes_[rel] = std::move(sha256); }
  // Every file written so far → its SHA-256.
  const std::map<std::string, std::string>& hashes() const { return hashes_; }

 private:
  OutputDir() = default;
  std::string target_, staging_;
  bool committed_ = false;
  std::map<std::string, std::string> hashes_;
};

}  // namespace merian
