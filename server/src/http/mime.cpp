#include "http/mime.h"

#include <algorithm>
#include <cctype>
#include <map>

namespace merian::server {

MimeType mime_for(const std::filesystem::path& file) {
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
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  auto it = types.find(ext);
  if (it != types.end()) return it->second;
  return {"application/octet-stream", false};
}

}  // namespace merian::server
