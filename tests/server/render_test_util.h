// Shared helpers of the render tests: a cube mesh, the default style, the pass graph.
#pragma once
#include <cstdlib>
#include <fstream>
#include <string>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "pass_graph.h"
#include "pass_runner.h"
#include "png.h"

namespace merian::render::test {

inline std::string source_dir() { return MERIAN_SOURCE_DIR; }

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

inline nlohmann::json style(const std::string& name = "default") {
  return read_json(source_dir() + "/config/styles/" + name + ".json");
}

// Axis-aligned box [lo, hi] in the root frame (z up), flat normals, CCW outside.
inline MeshData box(glm::vec3 lo, glm::vec3 hi, float feature) {
  MeshData m;
  const glm::vec3 n[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& nn : n) {
    // Two tangents with cross(u, v) = n, so (c-u-v, c+u-v, c+u+v, c-u+v) is CCW seen from outside.
    glm::vec3 u = std::abs(nn.z) > 0.5f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
    u = glm::cross(u, nn);
    glm::vec3 v = glm::cross(nn, u);
    const glm::vec3 c = 0.5f * (lo + hi), h = 0.5f * (hi - lo);
    const uint32_t base = uint32_t(m.positions.size() / 3);
    const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
      glm::vec3 p = c + h * (nn + su[k] * u + sv[k] * v);
      m.positions.insert(m.positions.end(), {p.x, p.y, p.z});
      m.normals.insert(m.normals.end(), {nn.x, nn.y, nn.z});
      m.feature_ids.push_back(feature);
    }
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return m;
}

// Pixel (x right, y down) of a root-frame point.
inline glm::dvec2 project(const FrameCamera& cam, glm::dvec3 p) {
  glm::dvec4 c = cam.projection * cam.view * glm::dvec4(p, 1.0);
  glm::dvec3 ndc = glm::dvec3(c) / c.w;
  return {(ndc.x * 0.5 + 0.5) * cam.width, (0.5 - ndc.y * 0.5) * cam.height};
}

// With MERIAN_RENDER_DUMP=<dir> set: <dir>/<name>.png compares a rendered shadow
// mask with the truth (cyan rendered only, yellow truth only, black both) and
// <dir>/<name>-picture.png is the picture. Masks: 1 = shadowed, rows top-down.
inline void dump_shadow_comparison(const std::string& name, const std::vector<uint8_t>& rendered,
                                   const std::vector<uint8_t>& truth, const std::vector<uint8_t>& picture,
                                   int width, int height) {
  const char* dir = std::getenv("MERIAN_RENDER_DUMP");
  if (!dir) return;
  std::vector<uint8_t> rgba(rendered.size() * 4, 255);
  for (size_t i = 0; i < rendered.size(); ++i) {
    rgba[4 * i] = rendered[i] ? 0 : 255;
    rgba[4 * i + 1] = (rendered[i] && truth[i]) ? 0 : 255;
    rgba[4 * i + 2] = truth[i] ? 0 : 255;
  }
  using Out = std::pair<std::string, const std::vector<uint8_t>*>;
  for (const auto& [file, pixels] : {Out{name + ".png", &rgba}, Out{name + "-picture.png", &picture}}) {
    const auto png = encode_png(*pixels, width, height);
    std::ofstream(std::string(dir) + "/" + file, std::ios::binary)
        .write(reinterpret_cast<const char*>(png.data()), long(png.size()));
  }
}

}  // namespace merian::render::test
