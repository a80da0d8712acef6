// Content types by file extension, and which of them are worth compressing.
#pragma once
#include <string>
#include <string_view>

namespace merian::server {

struct MimeType {
  std::string type;
  bool compressible;  // text-like: gzip helps; .glb is Draco-compressed already
};

// By the extension of the last path segment, case-insensitive.
const MimeType& mime_for(std::string_view file);

// The extension of the last path segment, with its dot ("" if none).
std::string_view extension_of(std::string_view file);

}  // namespace merian::server
