// tileset.json (3D Tiles 1.1, docs/tile-format.md "tileset.json"): root
// transform ENU→ECEF; every tile with content has its own ENU frame at the
// ellipsoid under its centre (docs/tile-format.md "Frames"), its transform
// relative to its parent's frame; boxes in each tile's own frame;
// geometricError 0 for leaves, the measured error for generalized inner
// tiles (else the subtree's tallest building); refine REPLACE with
// generalized levels, else ADD.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "merian/pipeline.h"

namespace merian {
namespace {

using json = nlohmann::json;

// A box json (centre + half axes along the frame's axes) of a box in that frame.
json box(const Box& b) {
  if (b.empty()) return json::array({0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.01});
  auto half = [](double lo, double hi) { return std::max((hi - lo) / 2, 0.01); };
  return json::array({(b.lo.x + b.hi.x) / 2, (b.lo.y + b.hi.y) / 2, (b.lo.z + b.hi.z) / 2, half(b.lo.x, b.hi.x), 0.0, 0.0, 0.0,
                      half(b.lo.y, b.hi.y), 0.0, 0.0, 0.0, half(b.lo.z, b.hi.z)});
}

// An axis-aligned box json as a Box.
Box box_of(const json& b) {
  Box out;
  const double cx = b[0].get<double>(), cy = b[1].get<double>(), cz = b[2].get<double>();
  const double hx = b[3].get<double>(), hy = b[7].get<double>(), hz = b[11].get<double>();
  out.add(Vec3{cx - hx, cy - hy, cz - hz});
  out.add(Vec3{cx + hx, cy + hy, cz + hz});
  return out;
}

bool any_content(const TileNode& n) {
  if (n.content) return true;
  for (const auto& k : n.children)
    if (any_content(k)) return true;
  return false;
}

// Rigid (rotation + translation) matrices, column-major.
Mat4 mul(const Mat4& a, const Mat4& b) {
  Mat4 m{};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      for (int k = 0; k < 4; ++k) m[4 * c + r] += a[4 * k + r] * b[4 * c + k];
  return m;
}
Mat4 inverse_rigid(const Mat4& a) {
  Mat4 m{};
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m[4 * c + r] = a[4 * r + c];
  for (int r = 0; r < 3; ++r) m[12 + r] = -(m[r] * a[12] + m[4 + r] * a[13] + m[8 + r] * a[14]);
  m[15] = 1;
  return m;
}
// `to`'s frame from `from`'s (both → ECEF).
Mat4 relative(const Mat4& to, const Mat4& from) { return mul(inverse_rigid(to), from); }

// Box `b` (in the frame `m` maps from) enclosed along the axes of the frame `m` maps to.
Box moved(const Box& b, const Mat4& m) {
  Box out;
  if (b.empty()) return out;
  for (int corner = 0; corner < 8; ++corner) {
    const double p[3] = {corner & 1 ? b.hi.x : b.lo.x, corner & 2 ? b.hi.y : b.lo.y, corner & 4 ? b.hi.z : b.lo.z};
    out.add(Vec3{m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12], m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
                 m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]});
  }
  return out;
}

json matrix(const Mat4& m) { return json(m); }
Mat4 matrix_of(const json& j) {
  Mat4 m{};
  for (int i = 0; i < 16; ++i) m[i] = j[i].get<double>();
  return m;
}

// A tile json with its box in its own frame and that frame (→ ECEF).
struct Written {
  json tile;
  Box box;
  Mat4 frame;
};

// `parent`: the frame (→ ECEF) the parent's transforms lead to. A tile with
// content has its own frame (tile_frame); an inner tile without content
// stays in its parent's. Its box holds its content and its children's boxes.
Written tile(const TileNode& n, const Mat4& parent, bool replace) {
  Written w;
  json& t = w.tile;
  const bool own_frame = n.leaf() || n.content;
  w.frame = own_frame ? n.frame : parent;
  if (own_frame) t["transform"] = matrix(relative(parent, w.frame));
  if (own_frame) w.box = n.frame_bounds;
  json kids = json::array();
  for (const auto& k : n.children) {
    Written kw = tile(k, w.frame, replace);
    w.box.add(moved(kw.box, relative(w.frame, kw.frame)));
    kids.push_back(std::move(kw.tile));
  }
  t["boundingVolume"] = {{"box", box(w.box)}};
  if (n.leaf()) {
    t["geometricError"] = 0.0;
    // a leaf whose tile could not be written (its buildings are reported
    // incomplete) keeps its place but has no content
    if (!n.buildings.empty()) t["content"] = {{"uri", tile_uri(n)}};
  } else {
    t["geometricError"] = n.content ? n.geometric_error : n.max_height;
    if (n.content) t["content"] = {{"uri", tile_uri(n)}};
    t["children"] = std::move(kids);
  }
  // generalized levels depict everything below them: children replace them
  t["refine"] = replace ? "REPLACE" : "ADD";
  return w;
}

Written terrain_tile(const TerrainNode& n, const Mat4& parent) {
  Written w;
  json& t = w.tile;
  w.frame = n.frame;
  w.box = n.frame_bounds;
  t["transform"] = matrix(relative(parent, n.frame));
  t["geometricError"] = n.children.empty() ? 0.0 : n.geometric_error;
  t["content"] = {{"uri", terrain_uri(n)}};
  json kids = json::array();
  for (const auto& k : n.children) {
    Written kw = terrain_tile(k, n.frame);
    w.box.add(moved(kw.box, relative(n.frame, kw.frame)));
    kids.push_back(std::move(kw.tile));
  }
  t["boundingVolume"] = {{"box", box(w.box)}};
  if (!n.children.empty()) t["children"] = std::move(kids);
  t["refine"] = "REPLACE";
  return w;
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
  // the root becomes the root frame's; the buildings' root (possibly a tile
  // with its own frame) is a child in it
  const Mat4 b = matrix_of(buildings["transform"]);
  buildings["transform"] = matrix(relative(frame.enu_to_ecef, b));
  Box all = moved(box_of(buildings["boundingVolume"]["box"]), relative(frame.enu_to_ecef, b));
  Written t = terrain_tile(terrain, frame.enu_to_ecef);
  all.add(moved(t.box, relative(frame.enu_to_ecef, t.frame)));
  json root = {{"transform", frame.enu_to_ecef},
               {"boundingVolume", {{"box", box(all)}}},
               {"geometricError", std::max(tileset["geometricError"].get<double>(), terrain.geometric_error)},
               {"refine", "ADD"},
               {"children", json::array({buildings, std::move(t.tile)})}};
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
    r = {{"transform", frame.enu_to_ecef}, {"boundingVolume", {{"box", box(unit)}}}, {"geometricError", 0.0}, {"refine", "ADD"}};
  } else if (root.leaf() || root.content) {
    // a root with content: its own frame is the root's transform
    r = tile(root, root.frame, root.content).tile;
    r["transform"] = matrix(root.frame);
  } else {
    r = tile(root, frame.enu_to_ecef, any_content(root)).tile;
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

void add_ground(json& tileset, const std::vector<GroundTileOut>& tiles, const TileNode& root) {
  json& r = tileset["root"];
  // the frame the root's transform leads to (a root with content has its own)
  const Mat4 origin = matrix_of(r["transform"]);
  // the rule of an inner tile without content (the tallest building, at least 10 m),
  // whatever the root's own error: the ground is drawn where the buildings' leaves are,
  // not at a generalized overview
  const double error = std::max(root.max_height, 10.0);
  json kids = json::array();
  Box all;
  for (const auto& t : tiles) {
    all.add(moved(t.frame_bounds, relative(origin, t.frame)));
    kids.push_back({{"transform", matrix(relative(origin, t.frame))},
                    {"boundingVolume", {{"box", box(t.frame_bounds)}}},
                    {"geometricError", 0.0},
                    {"content", {{"uri", t.uri}}},
                    {"refine", "ADD"}});
  }
  json node = {{"boundingVolume", {{"box", box(all)}}}, {"geometricError", error}, {"refine", "ADD"}, {"children", kids}};
  // the root's box holds the ground too
  all.add(box_of(r["boundingVolume"]["box"]));
  r["boundingVolume"]["box"] = box(all);
  if (!r.contains("children")) r["children"] = json::array();
  r["children"].push_back(std::move(node));
  r["geometricError"] = std::max(r["geometricError"].get<double>(), error);
  tileset["geometricError"] = std::max(tileset["geometricError"].get<double>(), error);
}

std::string canonical_json(const json& j) { return j.dump(2) + "\n"; }

}  // namespace merian
