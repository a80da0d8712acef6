#include "tileset.h"

#include <cctype>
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

// extras.merian_ground as the tiler wrote it; "" or what is wrong with it
// (the viewer's client/src/core/ground.js groundOf checks the same).
std::string read_ground(const json& g, merian::Ground& out) {
  const std::string what = "extras.merian_ground: ";
  if (!g.is_object()) return what + "not an object";
  for (const char* k : {"x0", "y0", "spacing"})
    if (!g.contains(k) || !g[k].is_number()) return what + k + " is not a number";
  if (!(g["spacing"].get<double>() > 0)) return what + "spacing must be positive";
  for (const char* k : {"nx", "ny"})
    if (!g.contains(k) || !g[k].is_number_integer() || g[k].get<long>() < 1) return what + "nx and ny must be positive integers";
  const long nx = g["nx"].get<long>(), ny = g["ny"].get<long>();
  if (!g.contains("heights") || !g["heights"].is_array() || long(g["heights"].size()) != nx * ny)
    return what + "heights must hold nx × ny = " + std::to_string(nx * ny) + " numbers";
  out.x0 = g["x0"].get<double>(), out.y0 = g["y0"].get<double>(), out.spacing = g["spacing"].get<double>();
  out.nx = int(nx), out.ny = int(ny);
  for (const auto& h : g["heights"]) {
    if (!h.is_number()) return what + "heights must be numbers";
    out.heights.push_back(h.get<float>());
  }
  out.measured.assign(out.heights.size(), 1);
  return "";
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
  std::function<int(const json&, int, const std::string&, int)> visit =
      [&](const json& tile, int parent_index, const std::string& where, int depth) -> int {
    const glm::dmat4 parent = depth == 0 ? glm::dmat4(1.0) : ts.nodes[size_t(parent_index)].transform;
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
    if (!tile.contains("geometricError") || !tile["geometricError"].is_number() ||
        !(tile["geometricError"].get<double>() >= 0)) {
      error = where + ": geometricError missing or negative";
      return -1;
    }
    n.geometric_error = tile["geometricError"].get<double>();
    // 3D Tiles: refine is inherited; a root without one is REPLACE (as the viewer reads it).
    n.replace = depth == 0 ? true : ts.nodes[size_t(parent_index)].replace;
    if (tile.contains("refine")) {
      std::string r = tile["refine"].is_string() ? tile["refine"].get<std::string>() : tile["refine"].dump();
      for (auto& ch : r) ch = char(std::toupper(static_cast<unsigned char>(ch)));
      if (r != "ADD" && r != "REPLACE") {
        error = where + ": refine " + (tile["refine"].is_string() ? tile["refine"].get<std::string>() : r) +
                " is neither ADD nor REPLACE";
        return -1;
      }
      n.replace = r == "REPLACE";
    }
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
        int child = visit(kids[i], index, where + ".children[" + std::to_string(i) + "]",
                          depth + 1);
        if (child < 0) return -1;
        ts.nodes[size_t(index)].children.push_back(child);
      }
    }
    return index;
  };
  try {
    visit(doc["root"], -1, "root", 0);
  } catch (const json::exception& e) {
    return R::failure(path + ": " + e.what());
  }
  if (!error.empty()) return R::failure(path + ": " + error);
  if (doc.contains("extras") && doc["extras"].is_object() && doc["extras"].contains("merian_ground"))
    if (std::string bad = read_ground(doc["extras"]["merian_ground"], ts.ground); !bad.empty()) return R::failure(path + ": " + bad);
  return R::success(std::move(ts));
}

double box_radius(const TileNode& node) {
  return std::sqrt(glm::dot(node.half_axes[0], node.half_axes[0]) + glm::dot(node.half_axes[1], node.half_axes[1]) +
                   glm::dot(node.half_axes[2], node.half_axes[2]));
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

Selection select_tiles(const Tileset& ts, const FrameCamera& cam, double max_sse,
                       const std::function<bool(int)>& ready) {
  // The rule of client/src/core/traversal.js, step for step (tests/data/selection).
  Selection out;
  if (ts.nodes.empty()) return out;
  const double k = double(cam.height) / (2.0 * std::tan(cam.fov * M_PI / 360.0));
  auto is_ready = [&](int i) { return !ready || ready(i); };
  std::function<bool(int, Selection&)> visit = [&](int i, Selection& sel) -> bool {
    const TileNode& n = ts.nodes[size_t(i)];
    if (!box_in_frustum(n, cam)) return true;
    const double d = box_distance(n, cam.eye);
    const double sse = d <= 0 ? INFINITY : n.geometric_error * k / d;
    const bool refine = !n.children.empty() && sse > max_sse;
    const bool own = !n.content.empty();
    if (!refine && own && n.replace && !n.children.empty() && !is_ready(i)) {
      // Zooming out onto a tile not loaded yet: its children, if all of them in view
      // are ready, stand in for it (nothing of theirs is requested).
      std::vector<int> stand_ins;
      bool usable = true;
      for (int c : n.children) {
        if (!box_in_frustum(ts.nodes[size_t(c)], cam)) continue;
        stand_ins.push_back(c);
        usable = usable && !ts.nodes[size_t(c)].content.empty() && is_ready(c);
      }
      if (usable) sel.selected.insert(sel.selected.end(), stand_ins.begin(), stand_ins.end());
      else sel.selected.push_back(i);
      sel.requested.push_back(i);
      return false;
    }
    if (!refine || !n.replace) {
      bool all = true;
      if (own) {
        sel.selected.push_back(i);
        sel.requested.push_back(i);
        all = is_ready(i);
      }
      if (refine)
        for (int c : n.children) all = visit(c, sel) && all;
      return all;
    }
    Selection sub;
    bool sub_ready = true;
    for (int c : n.children) sub_ready = visit(c, sub) && sub_ready;
    auto append = [](std::vector<int>& to, const std::vector<int>& from) { to.insert(to.end(), from.begin(), from.end()); };
    if (!own || sub_ready) {
      append(sel.selected, sub.selected);
      append(sel.requested, sub.requested);
      return sub_ready;
    }
    // REPLACE with children not ready: the tile stands in for them while they load.
    sel.requested.push_back(i);
    append(sel.requested, sub.requested);
    if (is_ready(i)) {
      sel.selected.push_back(i);
      return true;
    }
    append(sel.selected, sub.selected);
    return false;
  };
  visit(0, out);
  return out;
}

}  // namespace merian::render
