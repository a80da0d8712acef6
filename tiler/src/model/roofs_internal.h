// Shared by the LoD2 roof files (roofs.cpp, roofs_shapes.cpp,
// roofs_skeleton.cpp, roofs_curved.cpp, roofs_mesh.cpp); not a public interface.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "merian/pipeline.h"
#include "skeleton.h"

namespace merian::roofs {

// A non-vertical roof face in the root frame: outer CCW and holes CW seen
// from above. Faces of one roof share vertices bit-identically.
struct RoofFace {
  std::vector<Vec3> outer;
  std::vector<std::vector<Vec3>> holes;
};

// One closed building solid: walls from `footprint` at `bottom` up to the
// roof's boundary, the roof faces, the ground cap.
struct Solid {
  Polygon footprint;
  double bottom = 0;
  std::vector<RoofFace> roof;
};

// Appends the solid (walls, roof, ground, each surface tagged) and verifies
// it is closed, 2-manifold and consistently oriented once welded in float;
// on failure nothing is appended and `why` says what broke.
bool emit_solid(const Solid& s, const Vec3& origin, uint32_t fid, Mesh& mesh, std::string& why);

// Heights of one roof: bottom, eaves and top after panoramic scaling.
struct Levels {
  double bottom = 0, eaves = 0, top = 0;
};
// `run`: the horizontal distance over which the roof rises (largest skeleton
// time, gable half-width, skillion depth), for roof:angle and the default angle.
Levels roof_levels(const Building& b, double run, const RoofOptions& opt);

// ---- shapes (roofs_shapes.cpp): faces over one footprint polygon
void roof_flat(const Polygon& p, double top, std::vector<RoofFace>& out);
// One plane falling towards `down` (unit, ENU).
void roof_skillion(const Polygon& p, Vec2 down, const Building& b, const RoofOptions& opt, Solid& s);
// Triangles to one apex at the centroid; false if the polygon is not star-shaped from it or has holes.
bool roof_pyramid(const Polygon& p, const Building& b, const RoofOptions& opt, Solid& s);
// Two planes meeting at a ridge along `along` (unit): convex polygons only.
bool roof_gable_convex(const Polygon& p, Vec2 along, const Building& b, const RoofOptions& opt, Solid& s);

bool is_convex(const Ring& r);
// Star-shaped from c with a margin — every edge's line at least min(5 % of its
// length, 0.5 m) from c, or with `strict` max of the two — and `run` the largest
// distance from c to an edge (the pyramid's and the revolution roofs' rise run).
bool star_shaped_from(const Ring& r, const Vec2& c, bool strict, double& run);
// Direction of the longest edge of the outer ring (unit).
Vec2 longest_edge_direction(const Ring& r);

// ---- two-slope and curved roofs (roofs_curved.cpp)
// Mansard / gambrel from a constant-slope roof (hipped skeleton, gabled): every
// face cut at 0.3 of the rise and lifted piecewise, the break at 0.7 of the roof
// height (steep below, flat-ish above). False (s untouched) if a face crosses
// the break more than once.
bool roof_two_slope(Solid& s, std::string& why);
// Surface of revolution: `profile` (r, h) from (1, 0) at the eaves to (0, 1) at
// the apex, r falling; rings of the outer ring scaled by r about its centroid at
// eaves + h × roof height. Untagged roof height: roof:angle 45° over the largest
// centroid–edge distance. False for holes or a footprint not star-shaped from
// its centroid.
bool roof_revolution(const Polygon& p, const std::vector<std::pair<double, double>>& profile, const Building& b,
                     const RoofOptions& opt, Solid& s, std::string& why);
// Barrel vault along `along` (unit) over a convex footprint without holes: a half
// circle across (12 planar strips); untagged roof height: 45° over the half width.
bool roof_barrel(const Polygon& p, Vec2 along, const Building& b, const RoofOptions& opt, Solid& s, std::string& why);
std::vector<std::pair<double, double>> dome_profile();   // quarter circle, 12 rings
std::vector<std::pair<double, double>> onion_profile();  // bulb with a concave neck to a point

// ---- skeleton (roofs_skeleton.cpp)
enum class SkeletonRoof { hipped, gabled, half_hipped };
// Strictly simple, CCW/CW, no near-duplicates or collinear vertices, holes
// clear of the shell; `local` is `fixed` minus `origin`. False with a reason.
bool skeleton_normalise(const Polygon& in, Polygon& fixed, Polygon& local, Vec2& origin, std::string& why);
// Every node inside the polygon, times equal to distances from the face's
// edge line, one face per contour edge. False with a reason.
bool skeleton_verify(const Polygon& local, const Skeleton& sk, std::string& why);
// Lifts the skeleton faces into roof faces (gable ends moved to the walls for
// gabled / half-hipped). `fixed` is the polygon in the root frame.
bool skeleton_roof(const Polygon& fixed, const Vec2& origin, const Skeleton& sk, SkeletonRoof kind,
                   const Building& b, const RoofOptions& opt, Solid& s, std::string& why);
// Douglas–Peucker per ring (closed), keeping at least 3 vertices.
Ring simplify_ring(const Ring& r, double tol);

}  // namespace merian::roofs
