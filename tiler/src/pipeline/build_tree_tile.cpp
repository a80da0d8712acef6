// Tree tiles (docs/tile-format.md "Trees"): the trees of one grid square as
// instances of the prototypes (EXT_mesh_gpu_instancing), in the square's own
// tile frame like every other content tile ("Frames").
#include <algorithm>
#include <cmath>

#include "merian/pipeline.h"

namespace merian {

std::vector<TreeTile> tree_grid(const std::vector<Tree>& trees, const Vec2& origin, double tile_size) {
  std::vector<TreeTile> out;
  if (trees.empty() || !(tile_size > 0)) return out;
  std::vector<std::pair<std::pair<int, int>, uint32_t>> cells;
  cells.reserve(trees.size());
  for (uint32_t i = 0; i < trees.size(); ++i)
    cells.push_back({{static_cast<int>(std::floor((trees[i].at.y - origin.y) / tile_size)),
                      static_cast<int>(std::floor((trees[i].at.x - origin.x) / tile_size))},
                     i});
  // by row (y), then column, then the tree list's order: the tiles' order and content never depend on the input's
  std::sort(cells.begin(), cells.end());
  for (const auto& [c, i] : cells) {
    const auto [y, x] = c;
    if (out.empty() || out.back().x != x || out.back().y != y)
      out.push_back({x, y, origin.x + x * tile_size, origin.y + y * tile_size, tile_size, {}});
    out.back().trees.push_back(i);
  }
  return out;
}

std::string tree_tile_uri(const TreeTile& t) {
  return "tiles/trees/" + std::to_string(t.x) + "/" + std::to_string(t.y) + ".glb";
}

BuiltTreeTile build_tree_tile(const TreeTile& tile, const std::vector<Tree>& trees, const Frame& frame, const TilerOptions& opt) {
  BuiltTreeTile out;
  out.centre = {tile.x0 + tile.size / 2, tile.y0 + tile.size / 2, 0};
  out.frame = tile_frame(frame, {out.centre.x, out.centre.y}, opt.encode.height_offset);
  // the feet, with the local vertical as their normal, through the exact map into the tile frame
  Mesh feet;
  for (uint32_t i : tile.trees) {
    const Tree& t = trees[i];
    feet.positions.insert(feet.positions.end(), {float(t.at.x - out.centre.x), float(t.at.z), float(-(t.at.y - out.centre.y))});
    feet.normals.insert(feet.normals.end(), {0.f, 1.f, 0.f});
  }
  to_tile_frame(frame, out.centre, opt.encode.height_offset, out.frame, feet);

  std::vector<TreeInstances> by_kind(kTreeKinds);
  for (std::size_t k = 0; k < tile.trees.size(); ++k) {
    const Tree& t = trees[tile.trees[k]];
    out.content.rows.push_back(t);
    TreeInstances& in = by_kind[static_cast<int>(t.kind)];
    const float* p = &feet.positions[3 * k];
    const float* up = &feet.normals[3 * k];
    in.translations.insert(in.translations.end(), p, p + 3);
    // yaw about glTF y, then y tilted onto the local vertical (the ellipsoid's
    // normal under the tree; microradians from y within a tile)
    const double h = t.yaw / 2;
    const double qy[4] = {0, std::sin(h), 0, std::cos(h)};
    const double ax = up[2], az = -up[0], c = up[1];  // y × up, cos of the tilt
    const double s = std::sqrt(std::max(0.0, (1 + c) / 2));
    double qt[4] = {0, 0, 0, 1};
    if (s > 1e-9) qt[0] = ax / (2 * s), qt[2] = az / (2 * s), qt[3] = s;
    // qt · qy
    const double q[4] = {qt[3] * qy[0] + qt[0] * qy[3] + qt[1] * qy[2] - qt[2] * qy[1],
                         qt[3] * qy[1] - qt[0] * qy[2] + qt[1] * qy[3] + qt[2] * qy[0],
                         qt[3] * qy[2] + qt[0] * qy[1] - qt[1] * qy[0] + qt[2] * qy[3],
                         qt[3] * qy[3] - qt[0] * qy[0] - qt[1] * qy[1] - qt[2] * qy[2]};
    const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double v : q) in.rotations.push_back(float(v / len));
    in.scales.insert(in.scales.end(), {float(t.crown), float(t.height), float(t.crown)});
    in.rows.push_back(static_cast<uint16_t>(k));
    // boxes: the crown's square around the foot, from the foot to the top
    const double r = t.crown / 2;
    out.bounds.add(Vec3{t.at.x - r, t.at.y - r, t.at.z}), out.bounds.add(Vec3{t.at.x + r, t.at.y + r, t.at.z + t.height});
    out.frame_bounds.add(Vec3{p[0] - r, -p[2] - r, p[1]}), out.frame_bounds.add(Vec3{p[0] + r, -p[2] + r, p[1] + t.height});
  }
  for (int k = 0; k < kTreeKinds; ++k) {
    TreeInstances& in = by_kind[k];
    if (in.rows.empty()) continue;
    TileContent& c = in.prototype;
    c.mesh = tree_prototype(static_cast<TreeKind>(k));
    c.features.push_back({});
    c.features.back().source_id = std::string("prototype/") + tree_kind_name(static_cast<TreeKind>(k));
    derive_edges(c.mesh, 0, opt.edges, c.edges);
    TileStats stats;
    finish_tile(c, opt, stats);
    out.content.kinds.push_back(std::move(in));
  }
  return out;
}

}  // namespace merian
