// Content types by file extension, and which of them are worth compressing.
#pragma once
#include <filesystem>
#include <string>

namespace merian::server {

struct MimeType {
  std::string type;
  bool compressible;  // text-like: gzip helps; .glb is Draco-compressed already
};

MimeType mime_for(const std::filesystem::path& file);

}  // namespace merian::server
