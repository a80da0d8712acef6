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
