// Synthetic scenes with analytic principal edges for the stroke tests
// (tests/e2e/strokes_*.test.mjs via merian-render-bench --scene): prisms in the
// root frame (z up) with flat normals and their MERIAN_npr_edges records.
#pragma once
#include <array>
#include <vector>

#include "pass_runner.h"

namespace merian::render {

// A right prism over a counter-clockwise footprint (x, y), from z = 0 to `height`:
// walls, top and bottom, feature id `feature`. Edges in this order: vertical seams
// (smooth — silhouette only — when neighbouring walls meet at less than
// `crease_degrees`, else wall corners), top rim (eave), bottom rim (footprint).
MeshData prism(const std::vector<std::array<float, 2>>& footprint, float height, float feature,
               double crease_degrees = 30.0);

// The regular n-gon of radius r around (cx, cy), counter-clockwise.
std::vector<std::array<float, 2>> ngon(int n, float r, float cx = 0, float cy = 0);

}  // namespace merian::render
