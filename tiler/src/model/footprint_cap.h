// The vertex cap per building after repair: the work of every later stage
// (triangulation, walls, edges, Draco) grows with a footprint's vertex count,
// and a 10^6-vertex ring took minutes. A footprint over the cap is
// simplified to it (Visvalingam–Whyatt, deterministic) and repaired again;
// the building keeps its row and names the fallback `footprint_vertex_cap`.
#pragma once
#include <cstddef>
#include <utility>
#include <vector>

#include "merian/model.h"

namespace merian {

// Vertices of all rings of a repaired footprint at most. OSM allows 2,000
// nodes per way, so only multipolygons of many rings (or generated data)
// come near it; a building at the cap tiles in about a second here.
inline constexpr std::size_t kMaxFootprintVertices = 10000;

std::size_t footprint_vertices(const std::vector<Polygon>& polys);

// The footprint's rings (outers, holes) with at most `cap` vertices in all:
// the vertex of least triangle area goes first (ties by position), a ring
// keeps at least 3; when even cap / 3 rings are too many, the rings of least
// area are left out. The rings come closed, for repair_footprint again, since
// simplifying can make a ring cross itself or a hole touch its shell.
std::pair<std::vector<Ring>, std::vector<Ring>> simplify_to_vertex_cap(const std::vector<Polygon>& polys,
                                                                       std::size_t cap);

}  // namespace merian
