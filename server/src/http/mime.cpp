#include "http/mime.h"

#include <algorithm>
#include <cctype>
#include <map>

namespace merian::server {

std::string_view extension_of(std::string_view file) {
  auto slash = file.rfind('/');
  std::string_view name = slash == std::string_view::npos ? file : file.substr(slash + 1);
  auto dot = name.rfind('.');
  if (dot == std::string_view::npos || dot == 0) return {};
  return name.substr(dot);
}

const MimeType& mime_for(std::string_view file) {
  static const std::map<std::string, MimeType> types = {
      {".glb", {"model/gltf-binary", false}},   // glTF 2.0 spec, media type registration
      {".gltf", {"model/gltf+json", true}},
      {".json", {"application/json", true}},
      {".map", {"application/json", true}},
      {".js", {"text/javascript", true}},       // RFC 9239
      {".mjs", {"text/javascript", true}},
      {".wasm", {"application/wasm", false}},
      {".png", {"image/png", false}},
      {".jpg", {"image/jpeg", false}},
      {".jpeg", {"image/jpeg", false}},
      {".webp", {"image/webp", false}},
      {".ktx2", {"image/ktx2", false}},
      {".svg", {"image/svg+xml", true}},
      {".html", {"text/html; charset=utf-8", true}},
      {".css", {"text/css; charset=utf-8", true}},
      {".txt", {"text/plain; charset=utf-8", true}},
      {".md", {"text/markdown; charset=utf-8", true}},
      {".glsl", {"text/plain; charset=utf-8", true}},
      {".vert", {"text/plain; charset=utf-8", true}},
      {".frag", {"text/plain; charset=utf-8", true}},
      {".vs", {"text/plain; charset=utf-8", true}},
      {".fs", {"text/plain; charset=utf-8", true}},
      {".xml", {"application/xml", true}},
      {".b3dm", {"application/octet-stream", false}},
      {".subtree", {"application/octet-stream", false}},
  };
  static const MimeType fallback{"application/octet-stream", false};
  std::string ext(extension_of(file));
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  auto it = types.find(ext);
  return it != types.end() ? it->second : fallback;
}

}  // namespace merian::server
