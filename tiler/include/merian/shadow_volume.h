// Shadow volumes of the tile's buildings in a light-independent form
// (docs/tile-format.md "Shadow volumes"): the renderer extrudes them
// for any sun direction in its vertex shader, so the sun can move freely.
//
// The form (after Brennan, "Shadow Volume Extrusion using a Vertex Shader",
// ShaderX 2002, and McGuire et al., "Fast, Practical and Robust Shadows", 2003):
// every vertex carries the normal of the one face it belongs to. The caster's
// own faces are the caps; every edge between two faces with different normals
// gets a degenerate quad (a₁ b₁ from face 1, a₂ b₂ from face 2, same positions,
// zero area). A vertex whose face looks away from the sun is moved along the
// light to below the ground (in the limit, to infinity): lit faces stay as the
// near cap, unlit faces become the far cap, and exactly the
// silhouette edges' quads open into the volume's sides. That is closed and
// consistently oriented only if the caster is a closed 2-manifold, so other
// casters are repaired (welded) or left out.
//
// Nothing of the volume is stored in a tile: every vertex it needs is a vertex
// of the building mesh (positions, flat face normals), and its triangles follow
// from the mesh's connectivity. The tiler derives it for its counts and marks
// the primitive; readers derive it again from the decoded primitive
// (tile_reader.cpp with this function, client/src/core/shadow_volume.js), so
// the volume costs no bytes (docs/tile-format.md "Shadow volumes").
#pragma once
#include <cstdint>
#include <vector>

#include "merian/model.h"

namespace merian {

struct ShadowOptions {
  bool enabled = true;
  double weld = 0.001;  // m: repair weld grid for casters that are not closed as given
};

struct ShadowStats {
  long casters = 0;    // buildings in the volume, as given
  long repaired = 0;   // closed only after welding vertices on the `weld` grid
  long left_out = 0;   // not a closed, consistently oriented 2-manifold: no shadow volume
  long quads = 0;      // degenerate edge quads written
};

// Appends the shadow volume of every building of `mesh` (its triangles grouped
// by feature id) to `out`: positions, normals (the vertex's face normal),
// feature ids, triangles. `left_out_ids` receives the feature ids left out.
ShadowStats derive_shadow_volumes(const Mesh& mesh, const ShadowOptions& opt, Mesh& out,
                                  std::vector<uint32_t>* left_out_ids = nullptr);

// True if the triangles form closed 2-manifolds with consistent orientation:
// every undirected edge (by vertex index) is used exactly twice, once in each
// direction. For tests and the ground-truth tools.
bool closed_two_manifold(const std::vector<uint32_t>& triangles);

}  // namespace merian
