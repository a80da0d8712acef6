// LoD2 buildings: one closed solid per footprint polygon with the roof its
// roof:shape asks for (OSM Simple 3D Buildings), after the seed's rule of
// "non-exact roof information without suggesting details that do not exist
// in the data": plain planes from the footprint, nothing invented.
//
//   flat                         flat cap at the top
//   skillion                     one plane falling towards roof:direction (else towards the longest edge)
//   gabled (+ saltbox)           convex: two planes, ridge along the longest edge
//                                (roof:orientation=across turns it, roof:direction sets the slopes' facing;
//                                untagged, a footprint with party walls runs it from party wall to party
//                                wall: `ridge_from_party_walls`);
//                                otherwise the skeleton with gable ends
//   hipped (+ side_hipped, anything else)   straight skeleton
//   gambrel, mansard             the gabled / hipped roof with two slopes (roofs_curved.cpp: break at
//                                0.3 of the run lifted to 0.7 of the roof height); else the one-slope roof
//   round                        barrel vault along the ridge (as gabled) over a convex footprint
//                                (roofs_curved.cpp, method "barrel"); else gabled, approximated
//   dome, onion                  surface of revolution (roofs_curved.cpp) over a footprint star-shaped
//                                from its centroid (method "revolution"); else pyramidal, approximated
//   half-hipped                  skeleton, gable walls up to half the roof height, small hips above
//   pyramidal (+ cone, tented)   one apex at the centroid; skeleton if not star-shaped
// Mapped shapes are noted as fallback `roof_shape_approximated`. Without a
// roof:shape tag the roof is `RoofOptions::default_shape`: "flat", or
// "plausible" — small, simple footprints of houses get a gabled (elongated,
// convex, or sharing party walls) or hipped roof (fallback `roof_shape_default`).
//
// Roof height: roof:height / roof:levels, else run × tan(roof:angle or the
// default angle), at most max_roof_fraction of the building; the top stays at
// the building's height. Skeleton roofs fall back skeleton → skeleton of the
// footprint simplified by `simplify_tolerance` (`roof_simplified`) → flat
// (`roof_flat`); why the skeleton failed is noted too (`roof_skeleton_failed`,
// `roof_skeleton_bounded` (over a work bound of skeleton.h: the same on any
// machine), `roof_skeleton_timeout` (the wall-clock guard: load-dependent),
// `roof_skeleton_crashed`).
#include <algorithm>
#include <array>
#include <cmath>

#include "geometry2d.h"
#include "roofs_internal.h"
#include "skeleton_pool.h"

namespace merian {
namespace {

using namespace roofs;

void note(RoofOutcome& o, const char* reason) {
  if (std::find(o.fallbacks.begin(), o.fallbacks.end(), reason) == o.fallbacks.end()) o.fallbacks.emplace_back(reason);
}

enum class Shape { flat, skillion, gabled, hipped, half_hipped, pyramidal, gambrel, mansard, dome, onion, round };

bool residential(const std::string& b, double area) {
  static constexpr std::array<std::string_view, 12> kinds = {
      "house", "detached", "semidetached_house", "terrace", "residential", "bungalow",
      "farm", "cabin", "hut", "shed", "garage", "church"};
  return std::find(kinds.begin(), kinds.end(), b) != kinds.end() || (b == "yes" && area < 250);
}

Shape pick_shape(const Building& b, const RoofOptions& opt, RoofOutcome& o) {
  const std::string& s = b.roof.shape;
  if (s.empty()) {
    if (opt.default_shape != "plausible" || b.footprint.size() != 1 || !b.footprint[0].holes.empty() ||
        b.area > 500 || b.footprint[0].outer.size() > 12 || !residential(b.building, b.area))
      return Shape::flat;
    note(o, "roof_shape_default");
    const Ring& r = b.footprint[0].outer;
    if (!is_convex(r)) return Shape::hipped;
    if (b.roof.party_ridge.x != 0 || b.roof.party_ridge.y != 0) return Shape::gabled;  // a terraced house
    const Vec2 u = longest_edge_direction(r);
    double lo = 1e300, hi = -1e300, lo2 = 1e300, hi2 = -1e300;
    for (const auto& p : r) {
      const double a = p.x * u.x + p.y * u.y, c = -p.x * u.y + p.y * u.x;
      lo = std::min(lo, a), hi = std::max(hi, a), lo2 = std::min(lo2, c), hi2 = std::max(hi2, c);
    }
    return (hi - lo) > 1.25 * (hi2 - lo2) ? Shape::gabled : Shape::hipped;
  }
  if (s == "flat") return Shape::flat;
  if (s == "skillion") return Shape::skillion;
  if (s == "gabled") return Shape::gabled;
  if (s == "hipped") return Shape::hipped;
  if (s == "half-hipped") return Shape::half_hipped;
  if (s == "pyramidal") return Shape::pyramidal;
  if (s == "gambrel") return Shape::gambrel;
  if (s == "mansard") return Shape::mansard;
  if (s == "dome") return Shape::dome;
  if (s == "onion") return Shape::onion;
  if (s == "round") return Shape::round;
  note(o, "roof_shape_approximated");
  if (s == "saltbox") return Shape::gabled;
  if (s == "cone" || s == "tented") return Shape::pyramidal;
  return Shape::hipped;
}

Vec2 compass(double deg) { return {std::sin(deg * M_PI / 180), std::cos(deg * M_PI / 180)}; }

// normalise → skeleton (isolated) → verify → lift. False with the reason noted.
bool skeleton_solid(const Polygon& poly, SkeletonRoof kind, const Building& b, const RoofOptions& opt, Solid& s,
                    RoofOutcome& o) {
  Polygon fixed, local;
  Vec2 origin;
  std::string why;
  // the vertex bound first: normalising a polygon over it is work wasted
  SkeletonWork size;
  size.vertices = poly.outer.size();
  for (const auto& h : poly.holes) size.vertices += h.size();
  if (why = skeleton_over_bound(size); !why.empty()) return o.detail = why, note(o, "roof_skeleton_bounded"), false;
  if (!skeleton_normalise(poly, fixed, local, origin, why)) return o.detail = why, note(o, "roof_skeleton_failed"), false;
  Skeleton sk;
  const SkeletonStatus st = skeleton_call(local, opt, sk, why);
  o.detail = why;
  if (st == SkeletonStatus::bounded) return note(o, "roof_skeleton_bounded"), false;
  if (st == SkeletonStatus::timeout) return note(o, "roof_skeleton_timeout"), false;
  if (st == SkeletonStatus::crashed) return note(o, "roof_skeleton_crashed"), false;
  if (st != SkeletonStatus::ok || !skeleton_verify(local, sk, why) || !skeleton_roof(fixed, origin, sk, kind, b, opt, s, why))
    return o.detail = why, note(o, "roof_skeleton_failed"), false;
  return true;
}

}  // namespace

double scaled_top(const Building& b, const RoofOptions& opt) {
  return b.height * std::max(opt.body_height_scale, opt.lod2 ? opt.roof_height_scale : opt.body_height_scale);
}

bool build_lod2(const Building& b, const Vec3& origin, uint32_t fid, const RoofOptions& opt, Mesh& mesh,
                RoofOutcome& o) {
  o = {};
  const std::size_t v0 = mesh.vertex_count(), i0 = mesh.indices.size();
  const Shape shape = opt.force_method == "flat" ? Shape::flat : pick_shape(b, opt, o);
  std::string why;
  std::string method;
  bool broken = false;
  auto flat = [&](const Polygon& p) {
    Solid s;
    s.footprint = p;
    s.bottom = b.min_height * opt.body_height_scale;
    roof_flat(p, b.height * opt.body_height_scale, s.roof);
    return emit_solid(s, origin, fid, mesh, why);
  };
  for (const Polygon& given : b.footprint) {
    Polygon simplified;
    if (opt.force_method == "skeleton_simplified") {
      simplified.outer = simplify_ring(given.outer, opt.simplify_tolerance);
      for (const auto& h : given.holes) simplified.holes.push_back(simplify_ring(h, opt.simplify_tolerance));
    }
    const Polygon& poly = opt.force_method == "skeleton_simplified" ? simplified : given;
    Solid s;
    bool ok = false;
    std::string m;
    // mansard / gambrel: the constant-slope solid with the break; else that solid, approximated
    auto emit = [&](Solid& sol) {
      if (shape == Shape::mansard || shape == Shape::gambrel) {
        Solid two = sol;
        std::string w;
        if (roof_two_slope(two, w) && emit_solid(two, origin, fid, mesh, why)) return true;
        o.detail = w.empty() ? why : w;
        note(o, "roof_shape_approximated");
      }
      return emit_solid(sol, origin, fid, mesh, why);
    };
    if (shape == Shape::flat) {
      if (!flat(poly)) { broken = true; break; }
      method = "flat";
      continue;
    }
    if (shape == Shape::skillion) {
      const Vec2 d = b.roof.direction >= 0 ? compass(b.roof.direction) : [&] {
        const Vec2 u = longest_edge_direction(poly.outer);
        return Vec2{u.y, -u.x};
      }();
      roof_skillion(poly, d, b, opt, s);
      ok = emit_solid(s, origin, fid, mesh, why), m = "skillion";
    } else if ((shape == Shape::dome || shape == Shape::onion) &&
               roof_revolution(poly, shape == Shape::dome ? dome_profile() : onion_profile(), b, opt, s, why)) {
      ok = emit_solid(s, origin, fid, mesh, why), m = "revolution";
    } else if ((shape == Shape::pyramidal || shape == Shape::dome || shape == Shape::onion) &&
               roof_pyramid(poly, b, opt, s)) {
      if (shape != Shape::pyramidal) o.detail = why, note(o, "roof_shape_approximated");
      ok = emit_solid(s, origin, fid, mesh, why), m = "pyramid";
    } else if ((shape == Shape::gabled || shape == Shape::gambrel || shape == Shape::round) && poly.holes.empty() &&
               is_convex(poly.outer)) {
      Vec2 along = longest_edge_direction(poly.outer);
      if (b.roof.direction >= 0) {
        const Vec2 d = compass(b.roof.direction);
        along = {-d.y, d.x};
      } else if (b.roof.orientation == "across") {
        along = {-along.y, along.x};
      } else if (b.roof.orientation.empty() && (b.roof.party_ridge.x != 0 || b.roof.party_ridge.y != 0)) {
        along = b.roof.party_ridge;  // from party wall to party wall (party_walls.cpp)
        note(o, "ridge_from_party_walls");
      }
      if (shape == Shape::round) {
        ok = roof_barrel(poly, along, b, opt, s, why) && emit_solid(s, origin, fid, mesh, why), m = "barrel";
        if (!ok) o.detail = why, note(o, "roof_shape_approximated");
      }
      if (!ok) ok = roof_gable_convex(poly, along, b, opt, s) && emit(s), m = "gable";
    }
    if (!ok) {
      if (shape == Shape::dome || shape == Shape::onion || shape == Shape::round) {
        if (!why.empty()) o.detail = why;
        note(o, "roof_shape_approximated");
      }
      const SkeletonRoof kind = shape == Shape::gabled || shape == Shape::gambrel || shape == Shape::round ? SkeletonRoof::gabled
                                : shape == Shape::half_hipped ? SkeletonRoof::half_hipped
                                                              : SkeletonRoof::hipped;
      if (skeleton_solid(poly, kind, b, opt, s, o) && emit(s)) {
        ok = true, m = "skeleton";
      } else {
        Polygon simple{simplify_ring(poly.outer, opt.simplify_tolerance), {}};
        for (const auto& h : poly.holes) simple.holes.push_back(simplify_ring(h, opt.simplify_tolerance));
        if (skeleton_solid(simple, kind, b, opt, s, o) && emit(s)) {
          ok = true, m = "skeleton_simplified";
          note(o, "roof_simplified");
        }
      }
    }
    if (!ok) {
      if (!why.empty()) o.detail = why;
      note(o, "roof_flat");
      if (!flat(poly)) { broken = true; break; }
      m = "flat";
    }
    // the building's method: the least exact one any of its polygons took
    static constexpr std::array<std::string_view, 8> rank = {"flat", "skeleton_simplified", "skeleton", "skillion", "pyramid", "gable", "barrel", "revolution"};
    auto r = [&](const std::string& x) { return std::find(rank.begin(), rank.end(), x) - rank.begin(); };
    if (method.empty() || r(m) < r(method)) method = m;
  }
  if (broken) {
    // even a flat solid failed (the caller's LoD1 path has the hull
    // fallback): undo the whole building
    mesh.positions.resize(3 * v0), mesh.normals.resize(3 * v0), mesh.feature_ids.resize(v0);
    mesh.surfaces.resize(std::min(mesh.surfaces.size(), v0)), mesh.indices.resize(i0);
    return false;
  }
  o.method = method;
  return true;
}

}  // namespace merian
