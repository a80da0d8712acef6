#include "tileset.h"

#include <cmath>
#include <fstream>
#include <functional>

#include <nlohmann/json.hpp>

namespace merian::render {
namespace {

using nlohmann::json;

glm::dmat4 matrix_of(const json& t) {
  glm::dmat4 m(1.0);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) m[c][r] = t[size_t(c * 4 + r)].get<double>();  // column-major, like glTF
  return m;
}

}  // namespace

Result<Tileset> load_tileset(const std::string& dir) {
  using R = Result<Tileset>;
  const std::string path = dir + "/tileset.json";
  std::ifstream in(path);
  if (!in) return R::failure(path + ": cannot read");
  json doc = json::parse(in, nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || !doc.contains("root") || !doc["root"].is_object())
    return R::failure(path + ": not a tileset (no root tile)");
  Tileset ts;
  std::string error;
  std::function<int(const json&, const glm::dmat4&, const std::string&, int)> visit =
      [&](const json& tile, const glm::dmat4& parent, const std::string& where, int depth) -> int {
    if (!error.empty()) return -1;
    if (depth > 64) { error = where + ": tree deeper than 64"; return -1; }
    TileNode n;
    glm::dmat4 own(1.0);
    if (tile.contains("transform")) {
      if (!tile["transform"].is_array() || tile["transform"].size() != 16) { error = where + ".transform: expected 16 numbers"; return -1; }
      own = matrix_of(tile["transform"]);
    }
    if (depth == 0) {
      ts.root_transform = own;  // the root's transform takes the root frame to ECEF
      n.transform = glm::dmat4(1.0);
    } else {
      n.transform = parent * own;
    }
    const json* box = tile.contains("boundingVolume") ? &tile["boundingVolume"] : nullptr;
    if (!box || !box->contains("box") || !(*box)["box"].is_array() || (*box)["box"].size() != 12) {
      error = where + ".boundingVolume: only box volumes are supported";
      return -1;
    }
    const json& b = (*box)["box"];
    const glm::dmat3 rot(n.transform);
    n.centre = glm::dvec3(n.transform * glm::dvec4(b[0].get<double>(), b[1].get<double>(), b[2].get<double>(), 1.0));
    for (int i = 0; i < 3; ++i)
      n.half_axes[i] = rot * glm::dvec3(b[size_t(3 + 3 * i)].get<double>(), b[size_t(4 + 3 * i)].get<double>(),
                                        b[size_t(5 + 3 * i)].get<double>());
    n.geometric_error = tile.value("geometricError", 0.0);
    if (tile.contains("content") && tile["content"].contains("uri")) {
      const std::string uri = tile["content"]["uri"].get<std::string>();
      // Only relative paths inside the tileset directory: this is a server reading files.
      if (uri.empty() || uri[0] == '/' || uri.find("://") != std::string::npos || uri.find('\\') != std::string::npos ||
          ("/" + uri + "/").find("/../") != std::string::npos) {
        error = where + ".content.uri '" + uri + "': must be a relative path inside the tileset directory";
        return -1;
      }
      if (uri.size() >= 5 && uri.compare(uri.size() - 5, 5, ".json") == 0) {
        error = where + ".content.uri '" + uri + "': external tilesets are not supported";
        return -1;
      }
      n.content = dir + "/" + uri;
    }
    const int index = int(ts.nodes.size());
    ts.nodes.push_back(n);
    if (tile.contains("children") && tile["children"].is_array()) {
      const auto& kids = tile["children"];
      for (size_t i = 0; i < kids.size(); ++i) {
        int child = visit(kids[i], ts.nodes[size_t(index)].transform, where + ".children[" + std::to_string(i) + "]",
                          depth + 1);
        if (child < 0) return -1;
        ts.nodes[size_t(index)].children.push_back(child);
      }
    }
    return index;
  };
  try {
    visit(doc["root"], glm::dmat4(1.0), "root", 0);
  } catch (const json::exception& e) {
    return R::failure(path + ": " + e.what());
  }
  if (!error.empty()) return R::failure(path + ": " + error);
  return R::success(std::move(ts));
}

double box_distance(const TileNode& n, const glm::dvec3& p) {
  const glm::dvec3 d = p - n.centre;
  double sum = 0;
  for (const auto& axis : n.half_axes) {
    const double len = glm::length(axis);
    if (len < 1e-12) continue;
    const double excess = std::max(0.0, std::abs(glm::dot(d, axis) / len) - len);
    sum += excess * excess;
  }
  return std::sqrt(sum);
}

bool box_in_frustum(const TileNode& n, const FrameCamera& cam) {
  // Planes of proj * view (Gribb & Hartmann 2001), inside where dot(plane, p) >= 0.
  const glm::dmat4 m = cam.projection * cam.view;
  const glm::dvec4 row[4] = {{m[0][0], m[1][0], m[2][0], m[3][0]},
                             {m[0][1], m[1][1], m[2][1], m[3][1]},
                             {m[0][2], m[1][2], m[2][2], m[3][2]},
                             {m[0][3], m[1][3], m[2][3], m[3][3]}};
  const glm::dvec4 planes[6] = {row[3] + row[0], row[3] - row[0], row[3] + row[1],
                                row[3] - row[1], row[3] + row[2], row[3] - row[2]};
  for (const auto& pl : planes) {
    const glm::dvec3 nrm(pl);
    double radius = 0;
    for (const auto& axis : n.half_axes) radius += std::abs(glm::dot(nrm, axis));
    if (glm::dot(nrm, n.centre) + pl.w < -radius) return false;
  }
  return true;
}

std::vector<int> select_tiles(const Tileset& ts, const FrameCamera& cam, double max_sse) {
  std::vector<int> out;
  if (ts.nodes.empty()) return out;
  const double k = double(cam.height) / (2.0 * std::tan(cam.fov * M_PI / 360.0));
  std::function<void(int)> visit = [&](int i) {
    const TileNode& n = ts.nodes[size_t(i)];
    if (!box_in_frustum(n, cam)) return;
    if (!n.content.empty()) out.push_back(i);
    const double d = box_distance(n, cam.eye);
    const double sse = d <= 0 ? INFINITY : n.geometric_error * k / d;
    if (sse > max_sse)
      for (int c : n.children) visit(c);
  };
  visit(0);
  return out;
}

}  // namespace merian::render
