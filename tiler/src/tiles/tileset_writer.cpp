// tileset.json (3D Tiles 1.1, docs/tile-format.md "tileset.json"): root
// transform ENU→ECEF; content only in leaves, each with a translation to its
// centre; boxes in each tile's own frame; geometricError 0 for leaves and the
// subtree's tallest building for inner tiles; refine ADD.
#include <cmath>
#include <cstdio>

#include "merian/pipeline.h"

namespace merian {
namespace {

using json = nlohmann::json;

json box(const Box& b, const Vec3& frame_origin) {
  auto half = [](double lo, double hi) { return std::max((hi - lo) / 2, 0.01); };
  return json::array({(b.lo.x + b.hi.x) / 2 - frame_origin.x, (b.lo.y + b.hi.y) / 2 - frame_origin.y,
                      (b.lo.z + b.hi.z) / 2 - frame_origin.z, half(b.lo.x, b.hi.x), 0.0, 0.0, 0.0,
                      half(b.lo.y, b.hi.y), 0.0, 0.0, 0.0, half(b.lo.z, b.hi.z)});
}

json tile(const TileNode& n) {
  json t;
  if (n.leaf()) {
    t["transform"] = json::array({1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0,
                                  n.centre.x, n.centre.y, n.centre.z, 1.0});
    t["boundingVolume"] = {{"box", box(n.bounds, n.centre)}};
    t["geometricError"] = 0.0;
    // a leaf whose tile could not be written (its buildings are reported
    // incomplete) keeps its place but has no content
    if (!n.buildings.empty()) t["content"] = {{"uri", tile_uri(n)}};
  } else {
    t["boundingVolume"] = {{"box", box(n.bounds, {})}};
    t["geometricError"] = n.max_height;
    json kids = json::array();
    for (const auto& k : n.children) kids.push_back(tile(k));
    t["children"] = std::move(kids);
  }
  t["refine"] = "ADD";
  return t;
}

}  // namespace

void finish_bounds(TileNode& n) {
  if (n.leaf()) return;
  n.bounds = Box{};
  n.max_height = 0;
  for (auto& k : n.children) {
    finish_bounds(k);
    n.bounds.add(k.bounds);
    n.max_height = std::max(n.max_height, k.max_height);
  }
}

std::string tile_uri(const TileNode& n) {
  return "tiles/" + std::to_string(n.level) + "/" + std::to_string(n.x) + "/" + std::to_string(n.y) + ".glb";
}

json make_tileset(const TileNode& root, const Frame& frame, const std::string& generator) {
  json r;
  if (root.leaf() && root.buildings.empty() && root.bounds.empty()) {
    // nothing to draw: still a valid tileset, a root without content (a unit
    // box at the origin of the frame), so that consumers need no special case
    Box unit;
    unit.add(Vec3{-0.5, -0.5, 0});
    unit.add(Vec3{0.5, 0.5, 1});
    r = {{"transform", frame.enu_to_ecef}, {"boundingVolume", {{"box", box(unit, {})}}}, {"geometricError", 0.0}, {"refine", "ADD"}};
  } else if (root.leaf()) {
    r = tile(root);
    // the root's own transform is the ENU→ECEF one; fold the leaf's
    // translation into it
    std::array<double, 16> m = frame.enu_to_ecef;
    for (int row = 0; row < 3; ++row)
      m[12 + row] += m[row] * root.centre.x + m[4 + row] * root.centre.y + m[8 + row] * root.centre.z;
    r["transform"] = m;
  } else {
    r = tile(root);
    r["transform"] = frame.enu_to_ecef;
  }
  return {{"asset", {{"version", "1.1"}, {"generator", generator}}},
          {"geometricError", r["geometricError"]},
          {"root", r}};
}

std::string canonical_json(const json& j) { return j.dump(2) + "\n"; }

}  // namespace merian
