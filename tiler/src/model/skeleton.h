// The straight skeleton of one polygon as plain data, so that the CGAL call
// can run in another process (skeleton_pool.h) and its answer cross a pipe.
// Coordinates are local (the caller subtracts an origin first).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "merian/model.h"

namespace merian {

struct SkeletonNode {
  double x = 0, y = 0;
  double time = 0;  // offset distance at which the wavefront reaches the node (0 on the contour)
  int32_t ring = -1, index = -1;  // contour vertices: ring (0 outer, 1.. holes) and vertex index
};

// The face traced by one contour edge (ring, edge = vertex index of its
// start): its boundary as node indices, counter-clockwise, starting with the
// edge's start vertex and then its end vertex.
struct SkeletonFace {
  int32_t ring = 0, edge = 0;
  std::vector<uint32_t> nodes;
};

struct Skeleton {
  std::vector<SkeletonNode> nodes;
  std::vector<SkeletonFace> faces;
};

enum class SkeletonStatus { ok, failed, bounded, timeout, crashed };

// Deterministic work bounds of one skeleton call (counts of the input and of
// CGAL's events, never the clock). CGAL's initialisation tests every reflex
// vertex against every edge for split events (O(r·n)), its propagation
// creates and processes events; measured by `merian-bench skeleton_bounds`
// (docs/tile-format.md "Work bounds").
constexpr std::size_t kSkeletonMaxVertices = 5000;
constexpr double kSkeletonMaxSplitTests = 2e6;  // reflex vertices × vertices
constexpr long kSkeletonMaxEvents = 50000;

struct SkeletonWork {
  std::size_t vertices = 0, reflex = 0;
};
SkeletonWork skeleton_work(const Polygon& local);
// Why the polygon is over the input bounds, or "".
std::string skeleton_over_bound(const SkeletonWork& w);

// CGAL 5.5 create_interior_straight_skeleton_2 (EPICK). The polygon must be
// strictly simple: outer CCW, holes CW, strictly inside, not touching
// (skeleton_normalise in roofs_skeleton.cpp makes it so). Returns `failed`
// with a reason if CGAL gave no skeleton or one that does not map back onto
// the input rings, `bounded` if the input or CGAL's events passed a bound
// above. May hang or crash on bad input: call it through SkeletonPool.
// `events`, when given, receives the count of CGAL events (the benchmark's figure).
SkeletonStatus compute_skeleton(const Polygon& local, Skeleton& out, std::string& error, long* events = nullptr);

// Byte encoding of a polygon (request) and of a skeleton (answer) for pipes.
void encode_polygon(const Polygon& p, std::vector<uint8_t>& out);
bool decode_polygon(const uint8_t* data, std::size_t n, Polygon& p);
void encode_skeleton(const Skeleton& s, std::vector<uint8_t>& out);
bool decode_skeleton(const uint8_t* data, std::size_t n, Skeleton& s);

}  // namespace merian
