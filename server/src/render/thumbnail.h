// Server-side rendering of a tileset view to PNG with OSMesa, running the same
// shaders/ and shaders/passes.json as the WebGL2 client (docs/rendering.md).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "camera.h"
#include "merian/result.h"

namespace merian::render {

struct ThumbnailRequest {
  std::string tileset_dir;       // directory holding tileset.json
  bool use_bbox = false;         // camera from bbox instead of `camera`
  double bbox[4] = {0, 0, 0, 0}; // west, south, east, north (degrees)
  Camera camera;
  int width = 512, height = 512;
  nlohmann::json style;          // a parsed, validated config/styles/*.json
  double max_sse = 16;           // screen-space error threshold, pixels, if the style has no max_sse
};

// Owns the OSMesa contexts and a cache of decoded tiles. Safe to call from several
// threads at once.
class Renderer {
 public:
  virtual ~Renderer() = default;
  virtual Result<std::vector<uint8_t>> render_png(const ThumbnailRequest& request) = 0;
  // Raw RGBA8 rows top-down, for tests and benchmarks.
  virtual Result<std::vector<uint8_t>> render_rgba(const ThumbnailRequest& request) = 0;
};

// shader_dir holds the GLSL files and passes.json.
Result<std::unique_ptr<Renderer>> create_renderer(const std::string& shader_dir);

}  // namespace merian::render
