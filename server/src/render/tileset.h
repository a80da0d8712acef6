// tileset.json as a flat tree, and tile selection by screen-space error exactly
// as docs/rendering.md ("Tile selection") — client/src/core does the same.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "camera.h"
#include "merian/ground.h"
#include "merian/result.h"

namespace merian::render {

struct TileNode {
  glm::dmat4 transform{1.0};  // tile frame → root frame (product of the transforms below the root)
  glm::dvec3 centre{0.0};     // bounding box in the root frame
  glm::dvec3 half_axes[3] = {glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
  double geometric_error = 0;
  bool replace = true;        // refine REPLACE (inherited from the parent when absent), else ADD
  std::string content;        // absolute path of the .glb, or empty
  std::vector<int> children;
};

struct Tileset {
  glm::dmat4 root_transform{1.0};  // root frame → ECEF
  std::vector<TileNode> nodes;     // nodes[0] is the root
  // tileset.json extras.merian_ground (docs/tile-format.md "Terrain tiles"), heights
  // bilinear as the tiler's ground_height; the plane (flat) without one
  merian::Ground ground;
};

Result<Tileset> load_tileset(const std::string& dir);

// Half-diagonal of a node's box (client/src/core/bounds.js boxRadius).
double box_radius(const TileNode& node);
// Distance from a point to an oriented box (0 inside).
double box_distance(const TileNode& node, const glm::dvec3& p);
// False when the box is certainly outside the camera's frustum.
bool box_in_frustum(const TileNode& node, const FrameCamera& camera);
// What one view draws and loads (docs/rendering.md "Tile selection"), node
// indices in traversal order: `selected` the tiles with content to draw,
// `requested` those to load (selected plus the children a REPLACE tile waits for).
struct Selection {
  std::vector<int> selected, requested;
};
// `ready(i)`: node i's content is loaded (or failed for good); empty = all ready,
// the OSMesa renderer's case, which loads what it selects before drawing.
Selection select_tiles(const Tileset& tileset, const FrameCamera& camera, double max_sse,
                       const std::function<bool(int)>& ready = {});

}  // namespace merian::render
