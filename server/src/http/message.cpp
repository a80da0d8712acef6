#include "http/message.h"

#include <algorithm>

#include <unistd.h>

namespace merian::server {

Fd::~Fd() {
  if (fd_ >= 0) ::close(fd_);
}

const std::string* Request::header(std::string_view lower_name) const {
  for (auto& [k, v] : headers)
    if (k == lower_name) return &v;
  return nullptr;
}

void Response::set_header(std::string name, std::string value) {
  for (auto& [k, v] : headers) {
    if (k.size() == name.size() && std::equal(k.begin(), k.end(), name.begin(), [](char a, char b) {
          return (a | 0x20) == (b | 0x20);
        })) {
      v = std::move(value);
      return;
    }
  }
  headers.emplace_back(std::move(name), std::move(value));
}

const char* route_name(Route r) {
  switch (r) {
    case Route::kHealthz: return "healthz";
    case Route::kMetrics: return "metrics";
    case Route::kThumbnail: return "thumbnail";
    case Route::kTileset: return "tileset";
    case Route::kTilesetList: return "tilesets";
    case Route::kStyles: return "styles";
    case Route::kShaders: return "shaders";
    case Route::kVendor: return "vendor";
    case Route::kMount: return "mount";
    case Route::kClient: return "client";
    case Route::kOther:
    case Route::kCount: break;
  }
  return "other";
}

}  // namespace merian::server
