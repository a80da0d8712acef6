// Terrain tiles (docs/tile-format.md "Terrain tiles"): a quadtree of squares
// over the ground's grid, each meshed by mesh_terrain (RTIN) at a vertical
// error bound that halves per level down to the leaves, whose samples are the
// ground's own nodes. Tiles are ordinary merian tiles with one feature (the
// terrain of the square) whose faces are tagged ground, so every reader and
// both runners draw them like any content.
#include <algorithm>
#include <cmath>

#include "merian/pipeline.h"

namespace merian {
namespace {

void grow(TerrainNode& n, const Ground& g, int levels, const TerrainOptions& opt) {
  n.max_error = opt.error * std::ldexp(1.0, levels - n.level);
  if (n.level == levels) return;
  const double half = n.size / 2;
  const double gx1 = g.x0 + (g.nx - 1) * g.spacing, gy1 = g.y0 + (g.ny - 1) * g.spacing;
  for (int q = 0; q < 4; ++q) {
    TerrainNode k;
    k.level = n.level + 1;
    k.x = 2 * n.x + (q & 1), k.y = 2 * n.y + (q >> 1);
    k.x0 = n.x0 + (q & 1) * half, k.y0 = n.y0 + (q >> 1) * half, k.size = half;
    // squares wholly beyond the ground's grid hold nothing measured: left out
    if (k.x0 >= gx1 || k.y0 >= gy1) continue;
    grow(k, g, levels, opt);
    n.children.push_back(std::move(k));
  }
}

void collect(TerrainNode& n, std::vector<TerrainNode*>& out) {
  out.push_back(&n);
  for (auto& k : n.children) collect(k, out);
}

}  // namespace

TerrainNode terrain_tree(const Ground& g, const TerrainOptions& opt) {
  TerrainNode root;
  if (g.flat()) return root;
  const int span = std::max(g.nx, g.ny) - 1;
  int levels = 0;
  while ((opt.cells << levels) < span) ++levels;
  root.x0 = g.x0, root.y0 = g.y0;
  root.size = double(opt.cells << levels) * g.spacing;
  grow(root, g, levels, opt);
  return root;
}

std::vector<TerrainNode*> terrain_nodes(TerrainNode& root) {
  std::vector<TerrainNode*> out;
  if (root.size > 0) collect(root, out);
  return out;
}

std::string terrain_uri(const TerrainNode& n) {
  return "terrain/" + std::to_string(n.level) + "/" + std::to_string(n.x) + "/" + std::to_string(n.y) + ".glb";
}

BuiltTile build_terrain_tile(const TerrainNode& n, const Ground& g, const TerrainOptions& opt, double skirt) {
  BuiltTile out;
  const TerrainMesh m = mesh_terrain(g, n.x0, n.y0, n.size, opt.cells, n.max_error, skirt);
  out.geometric_error = m.max_error;
  for (const auto& v : m.vertices) out.bounds.add(v);
  out.centre = {n.x0 + n.size / 2, n.y0 + n.size / 2, 0};
  TileContent& c = out.content;
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Vec3& p = m.vertices[i];
    const Vec3& q = m.normals[i];
    // glTF y up: (east, up, -north) relative to the tile centre
    c.mesh.positions.insert(c.mesh.positions.end(), {float(p.x - out.centre.x), float(p.z - out.centre.z), float(-(p.y - out.centre.y))});
    c.mesh.normals.insert(c.mesh.normals.end(), {float(q.x), float(q.z), float(-q.y)});
    c.mesh.feature_ids.push_back(0);
    c.mesh.surfaces.push_back(uint8_t(Surface::ground));
  }
  c.mesh.indices = m.indices;
  FeatureRow row;
  row.source_id = "terrain/" + std::to_string(n.level) + "/" + std::to_string(n.x) + "/" + std::to_string(n.y);
  row.building = "terrain";
  c.features.push_back(row);
  // no outline, hence no MERIAN_npr_edges to derive edge records from: the
  // terrain's smooth seams are no strokes' business (its silhouettes come from the
  // image-space edge map); no shadow volume
  out.stats.vertices = c.mesh.vertex_count();
  out.stats.triangles = m.surface_triangles;
  return out;
}

}  // namespace merian
