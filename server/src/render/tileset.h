// tileset.json as a flat tree, and tile selection by screen-space error exactly
// as docs/rendering.md ("Tile selection") — client/src/core does the same.
#pragma once
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "camera.h"
#include "merian/result.h"

namespace merian::render {

struct TileNode {
  glm::dmat4 transform{1.0};  // tile frame → root frame (product of the transforms below the root)
  glm::dvec3 centre{0.0};     // bounding box in the root frame
  glm::dvec3 half_axes[3] = {glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
  double geometric_error = 0;
  std::string content;        // absolute path of the .glb, or empty
  std::vector<int> children;
};

struct Tileset {
  glm::dmat4 root_transform{1.0};  // root frame → ECEF
  std::vector<TileNode> nodes;     // nodes[0] is the root
};

Result<Tileset> load_tileset(const std::string& dir);

// Distance from a point to an oriented box (0 inside).
double box_distance(const TileNode& node, const glm::dvec3& p);
// False when the box is certainly outside the camera's frustum.
bool box_in_frustum(const TileNode& node, const FrameCamera& camera);
// Indices of the tiles to draw (those with content), in traversal order.
std::vector<int> select_tiles(const Tileset& tileset, const FrameCamera& camera, double max_sse);

}  // namespace merian::render
