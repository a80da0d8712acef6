// The ground: the one surface every stage stands things on and every renderer
// draws under them (docs/tile-format.md "Ground"). Without a DEM it is the
// plane z = `plane` (0) of the root frame; with --dem it is a heightfield
// sampled on a regular grid of the root frame (src/io/read_dem.cpp), bilinear
// between its nodes. Plain data plus free queries, so the model stages, the
// terrain meshing and the draped ground features all read the same surface.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "merian/model.h"

namespace merian {

struct Ground {
  // Heightfield nodes: heights[j * nx + i] is the ground's z at
  // (x0 + i * spacing, y0 + j * spacing), root frame metres. Empty: the plane.
  double x0 = 0, y0 = 0, spacing = 0;
  int nx = 0, ny = 0;
  std::vector<float> heights;
  // Per node: 1 where a DEM gave the height, 0 where it was filled (nodata,
  // outside every DEM; docs/tile-format.md "Ground" gives the fill rule).
  std::vector<uint8_t> measured;
  double plane = 0;  // z of the ground where there is no heightfield at all
  bool flat() const { return heights.empty(); }
};

// Lowest and highest ground under a footprint, and whether any DEM sample lies under it.
struct GroundRange {
  double lo = 0, hi = 0;
  bool measured = false;  // some of the ground under it came from a DEM
};

// The ground's z at (x, y): bilinear in the heightfield's cell holding the
// point; outside the grid, the nearest border point's height; the plane when flat.
double ground_height(const Ground& g, double x, double y);
// True where the height at (x, y) comes from a DEM: inside the grid and all
// four nodes of its cell measured. Always false for the plane.
bool ground_has_data(const Ground& g, double x, double y);
// Exact extremes of the bilinear surface over the polygons (outer rings and
// holes' area excluded): a bilinear cell has no interior extremum, so they lie
// at grid nodes inside, at ring vertices, where ring edges cross grid lines or
// at the stationary point of the height along an edge piece within one cell.
// An empty footprint gives {plane, plane}, not measured.
GroundRange ground_range(const Ground& g, const std::vector<Polygon>& footprint);

}  // namespace merian
