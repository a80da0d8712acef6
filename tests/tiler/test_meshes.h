// Synthetic meshes for tests that must not depend on the model stage.
#pragma once
#include "merian/model.h"

namespace merian::test {

// `n` axis-aligned boxes in a row (glTF frame), each its own feature, with
// flat normals (24 vertices, 12 triangles each) and its 12 edges as outline.
TileContent boxes(int n, float size = 10.0f, float spacing = 15.0f);

// Checks that every outline pair is an edge of some triangle. Returns the
// number of pairs that are not.
std::size_t outline_pairs_not_triangle_edges(const std::vector<uint32_t>& tris,
                                             const std::vector<uint32_t>& outline);

}  // namespace merian::test

namespace merian::test {

struct ClosedCheck {
  std::size_t triangles = 0;
  std::size_t edges_not_twice = 0;       // undirected edges not used by exactly two triangles
  std::size_t edges_same_direction = 0;  // used twice in the same direction: orientation flips
  double volume = 0;                     // divergence theorem; > 0 for outward-facing triangles
};

// Welds vertices by exact position (per feature id) and checks the triangles
// of feature `fid` (all if fid < 0) form closed, consistently oriented shells.
ClosedCheck check_closed(const std::vector<float>& positions, const std::vector<uint32_t>& feature_ids,
                         const std::vector<uint32_t>& indices, long fid = -1);

}  // namespace merian::test
