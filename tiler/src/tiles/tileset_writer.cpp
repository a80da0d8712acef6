// tileset.json (3D Tiles 1.1, docs/tile-format.md "tileset.json"): root
// transform ENU→ECEF; every tile with content has a translation to its
// centre (relative to its parent's frame); boxes in each tile's own frame;
// geometricError 0 for leaves, the measured error for generalized inner
// tiles (else the subtree's tallest building); refine REPLACE with
// generalized levels, else ADD.
#include <algorithm>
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

bool any_content(const TileNode& n) {
  if (n.content) return true;
  for (const auto& k : n.children)
    if (any_content(k)) return true;
  return false;
}

json translation(const Vec3& d) {
  return json::array({1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, d.x, d.y, d.z, 1.0});
}

// `origin`: the frame the parent's transforms lead to (root frame
// coordinates). A tile with content has its own frame at its centre; an
// inner tile without content stays in its parent's.
json tile(const TileNode& n, const Vec3& origin, bool replace) {
  json t;
  const bool own_frame = n.leaf() || n.content;
  const Vec3 o = own_frame ? n.centre : origin;
  if (own_frame) t["transform"] = translation({o.x - origin.x, o.y - origin.y, o.z - origin.z});
  t["boundingVolume"] = {{"box", box(n.bounds, o)}};
  if (n.leaf()) {
    t["geometricError"] = 0.0;
    // a leaf whose tile could not be written (its buildings are reported
    // incomplete) keeps its place but has no content
    if (!n.buildings.empty()) t["content"] = {{"uri", tile_uri(n)}};
  } else {
    t["geometricError"] = n.content ? n.geometric_error : n.max_height;
    if (n.content) t["content"] = {{"uri", tile_uri(n)}};
    json kids = json::array();
    for (const auto& k : n.children) kids.push_back(tile(k, o, replace));
    t["children"] = std::move(kids);
  }
  // generalized levels depict everything below them: children replace them
  t["refine"] = replace ? "REPLACE" : "ADD";
  return t;
}

json terrain_tile(const TerrainNode& n, const Vec3& origin) {
  json t;
  t["transform"] = translation({n.centre.x - origin.x, n.centre.y - origin.y, n.centre.z - origin.z});
  t["boundingVolume"] = {{"box", box(n.bounds, n.centre)}};
  t["geometricError"] = n.children.empty() ? 0.0 : n.geometric_error;
  t["content"] = {{"uri", terrain_uri(n)}};
  if (!n.children.empty()) {
    json kids = json::array();
    for (const auto& k : n.children) kids.push_back(terrain_tile(k, n.centre));
    t["children"] = std::move(kids);
  }
  t["refine"] = "REPLACE";
  return t;
}

// An axis-aligned box json (centre + half axes) moved by `d`, as a Box.
Box box_of(const json& b, const Vec3& d) {
  Box out;
  const double cx = b[0].get<double>() + d.x, cy = b[1].get<double>() + d.y, cz = b[2].get<double>() + d.z;
  const double hx = b[3].get<double>(), hy = b[7].get<double>(), hz = b[11].get<double>();
  out.add(Vec3{cx - hx, cy - hy, cz - hz});
  out.add(Vec3{cx + hx, cy + hy, cz + hz});
  return out;
}

}  // namespace

json ground_extras(const Ground& g) {
  // at most 128 × 128 nodes: enough for a camera to stay above the ground
  const int step = std::max(1, (std::max(g.nx, g.ny) + 127) / 128);
  const int nx = (g.nx - 1) / step + 1, ny = (g.ny - 1) / step + 1;
  json heights = json::array();
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      heights.push_back(std::round(ground_height(g, g.x0 + i * step * g.spacing, g.y0 + j * step * g.spacing) * 100) / 100);
  return {{"x0", g.x0}, {"y0", g.y0}, {"spacing", g.spacing * step}, {"nx", nx}, {"ny", ny}, {"heights", heights}};
}

json add_terrain(const json& tileset, const TerrainNode& terrain, const Ground& ground, const Frame& frame) {
  json buildings = tileset["root"];
  // the buildings' root transform is ENU→ECEF, possibly with its centre folded
  // in: recover that centre (R orthonormal: c = Rᵀ Δ) as its own translation
  const auto& m = buildings["transform"];
  double delta[3], c[3];
  for (int r = 0; r < 3; ++r) delta[r] = m[12 + r].get<double>() - frame.enu_to_ecef[12 + r];
  for (int k = 0; k < 3; ++k) c[k] = frame.enu_to_ecef[4 * k] * delta[0] + frame.enu_to_ecef[4 * k + 1] * delta[1] + frame.enu_to_ecef[4 * k + 2] * delta[2];
  buildings["transform"] = translation({c[0], c[1], c[2]});
  Box all = box_of(buildings["boundingVolume"]["box"], {c[0], c[1], c[2]});
  all.add(terrain.bounds);
  json root = {{"transform", frame.enu_to_ecef},
               {"boundingVolume", {{"box", box(all, {})}}},
               {"geometricError", std::max(tileset["geometricError"].get<double>(), terrain.geometric_error)},
               {"refine", "ADD"},
               {"children", json::array({buildings, terrain_tile(terrain, {})})}};
  json out = tileset;
  out["root"] = root;
  out["geometricError"] = std::max(tileset["geometricError"].get<double>(), terrain.geometric_error);
  out["extras"] = {{"merian_ground", ground_extras(ground)}};
  return out;
}

void finish_bounds(TileNode& n) {
  if (n.leaf()) return;
  n.bounds = n.content_bounds;
  n.max_height = 0;
  for (auto& k : n.children) {
    finish_bounds(k);
    n.bounds.add(k.bounds);
    n.max_height = std::max(n.max_height, k.max_height);
  }
}

std::string tile_uri(const TileNode& n) {
  return "tiles/" + (n.share.empty() ? "" : n.share + "/") + std::to_string(n.level) + "/" + std::to_string(n.x) + "/" + std::to_string(n.y) + ".glb";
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
  } else if (root.leaf() || root.content) {
    r = tile(root, root.centre, root.content);
    r.erase("transform");
    // the root's own transform is the ENU→ECEF one; fold the leaf's
    // translation into it
    std::array<double, 16> m = frame.enu_to_ecef;
    for (int row = 0; row < 3; ++row)
      m[12 + row] += m[row] * root.centre.x + m[4 + row] * root.centre.y + m[8 + row] * root.centre.z;
    r["transform"] = m;
  } else {
    r = tile(root, {}, any_content(root));
    r["transform"] = frame.enu_to_ecef;
  }
  // The error of drawing nothing at all: the old rule's tallest building, and
  // with generalized levels the distance of the whole footprint set from
  // nothing (half the root's diagonal), never below the root's own error.
  double none = r["geometricError"].get<double>();
  if (root.content)
    none = std::max(none, 0.5 * std::hypot(root.bounds.hi.x - root.bounds.lo.x, root.bounds.hi.y - root.bounds.lo.y));
  return {{"asset", {{"version", "1.1"}, {"generator", generator}}},
          {"geometricError", none},
          {"root", r}};
}

void add_ground(json& tileset, const std::vector<GroundTileOut>& tiles, const Box& bounds, const TileNode& root) {
  json& r = tileset["root"];
  // the frame the root's transform leads to (make_tileset folds a leaf's centre into it)
  const Vec3 origin = root.leaf() || root.content ? root.centre : Vec3{};
  // the rule of an inner tile without content (the tallest building, at least 10 m),
  // whatever the root's own error: the ground is drawn where the buildings' leaves are,
  // not at a generalized overview
  const double error = std::max(root.max_height, 10.0);
  json kids = json::array();
  for (const auto& t : tiles)
    kids.push_back({{"transform", translation({t.centre.x - origin.x, t.centre.y - origin.y, t.centre.z - origin.z})},
                    {"boundingVolume", {{"box", box(t.bounds, t.centre)}}},
                    {"geometricError", 0.0},
                    {"content", {{"uri", t.uri}}},
                    {"refine", "ADD"}});
  json node = {{"boundingVolume", {{"box", box(bounds, origin)}}}, {"geometricError", error}, {"refine", "ADD"}, {"children", kids}};
  if (!r.contains("children")) r["children"] = json::array();
  r["children"].push_back(std::move(node));
  r["geometricError"] = std::max(r["geometricError"].get<double>(), error);
  tileset["geometricError"] = std::max(tileset["geometricError"].get<double>(), error);
}

std::string canonical_json(const json& j) { return j.dump(2) + "\n"; }

}  // namespace merian
