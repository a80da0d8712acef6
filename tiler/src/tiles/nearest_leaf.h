// The leaf of a tile tree a point belongs to: the child whose square holds it,
// else the child nearest to it, level by level. Shared by partition() (squares in
// the root frame) and the shard grid (squares in unit Mercator coordinates); each
// says how a node's square is found.
#pragma once
#include <algorithm>
#include <cmath>

#include "merian/pipeline.h"

namespace merian {

struct Square {
  double x0, y0, size;  // lower-left corner and side
};

// square_of(const TileNode&) -> Square, in p's coordinates.
template <class SquareOf>
TileNode& nearest_leaf(TileNode& node, const Vec2& p, const SquareOf& square_of) {
  TileNode* n = &node;
  while (!n->leaf()) {
    TileNode* best = &n->children[0];
    double best_d = 1e300;
    for (auto& k : n->children) {
      const Square s = square_of(k);
      const double h = s.size / 2, cx = s.x0 + h, cy = s.y0 + h;
      const double dx = std::max(std::fabs(p.x - cx) - h, 0.0), dy = std::max(std::fabs(p.y - cy) - h, 0.0);
      const double d = dx * dx + dy * dy;
      if (d < best_d) best_d = d, best = &k;
    }
    n = best;
  }
  return *n;
}

}  // namespace merian
