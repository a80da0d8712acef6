// An inner tile's content (docs/tile-format.md "Levels"): hierarchical level
// of detail (HLOD) — the tile depicts every building below it, so that with
// refine REPLACE a view draws each building exactly once at any cut of the
// tree. Non-landmarks go through generalize_level at the tile's tolerance
// (its size / pixels_per_tile, one pixel when the tile fills 256 px);
// landmarks (the landmark tier) are never merged and never dropped: OSM
// landmarks keep their roofs on the simplified footprint, CityJSON landmarks
// their own triangles. Edges, edge records and shadow volumes as for leaves.
#include <algorithm>
#include <chrono>

#include "../generalize/mean_height.h"
#include "../model/geometry2d.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

void collect(const TileNode& n, std::vector<uint32_t>& out) {
  out.insert(out.end(), n.buildings.begin(), n.buildings.end());
  for (const auto& k : n.children) collect(k, out);
}

// A solid that stands for `members`: the building to extrude, and its row.
Building solid_building(const GenSolid& s, const std::vector<Building>& bs) {
  const Building& first = bs[s.members.front()];
  Building b;
  if (s.outlier) {
    b = first;
    b.landmark.clear();
  } else {
    b.source_id = "block/" + first.source_id;
    b.building = "block";
  }
  b.footprint = s.footprint;
  b.height = s.height;
  if (!s.keep_roof) b.roof = Roof{}, b.min_height = 0;
  return b;
}

// The LoD1 prism, else the prism of each polygon's convex hull (a simplified
// ring CGAL cannot triangulate cleanly still stands where it is).
bool extrude_or_hull(const Building& b, const Vec3& origin, uint32_t fid, Mesh& mesh) {
  std::vector<uint32_t> scratch;
  if (extrude_lod1(b, origin, fid, mesh, scratch)) return true;
  Building hull = b;
  hull.footprint.clear();
  for (const auto& p : b.footprint) hull.footprint.push_back({geo2::convex_hull(p.outer), {}});
  return extrude_lod1(hull, origin, fid, mesh, scratch);
}

// A solid stands on the lowest base of its members (docs/tile-format.md "Ground").
double solid_base(const GenSolid& s, const std::vector<Building>& bs) {
  double z = bs[s.members.front()].base;
  for (uint32_t m : s.members) z = std::min(z, bs[m].base);
  return z;
}

std::string member_ids(const std::vector<uint32_t>& members, const std::vector<Building>& bs) {
  std::string s;
  for (uint32_t i : members) s += (s.empty() ? "" : ",") + bs[i].source_id;
  return s;
}

}  // namespace

BuiltTile build_generalized_tile(const TileNode& node, const std::vector<Building>& bs, const CellMap& cells,
                                 const TilerOptions& opt) {
  BuiltTile out;
  TileContent& c = out.content;
  const auto t0 = Clock::now();
  const double tol = node.size / opt.generalize.pixels_per_tile;
  std::vector<uint32_t> below, common, landmarks;
  collect(node, below);
  std::sort(below.begin(), below.end());
  for (uint32_t i : below) {
    if (bs[i].footprint.empty()) continue;  // rows without geometry stay in their leaf
    (bs[i].landmark_tier.empty() ? common : landmarks).push_back(i);
  }
  out.level = generalize_level(bs, common, cells, tol, opt.generalize);
  GenLevel& g = out.level;
  // the landmark tier: always drawn, but no finer than the level's pixel — the
  // footprint simplified by the tolerance, the roof kept only where it is at
  // least a pixel high (else the prism at the mean height, as for outliers);
  // CityJSON landmarks keep their own triangles
  double landmark_error = 0;
  for (uint32_t i : landmarks) {
    const Building& b = bs[i];
    GenSolid s;
    s.members = {i};
    s.outlier = true;
    s.keep_roof = !b.landmark.empty() || b.roof.height >= tol;
    s.height = s.keep_roof ? b.height : mean_height(b);
    if (!s.keep_roof) landmark_error = std::max(landmark_error, 0.5 * std::min(b.roof.height, b.height));
    s.footprint = b.landmark.empty() ? simplify_footprint(b.footprint, tol) : b.footprint;
    landmark_error = std::max(landmark_error, hausdorff_distance(b.footprint, s.footprint, std::max(tol / 4, 0.25)));
    g.solids.push_back(std::move(s));
  }
  const double gen_ms = ms_between(t0, Clock::now());

  Box& bounds = out.bounds;
  for (const auto& s : g.solids) {
    const double z0 = solid_base(s, bs);
    for (const auto& p : s.footprint)
      for (const auto& v : p.outer)
        bounds.add(Vec3{v.x, v.y, z0}), bounds.add(Vec3{v.x, v.y, z0 + s.height * opt.roofs.body_height_scale});
  }
  for (uint32_t i : landmarks) bounds.add(Vec3{bs[i].centroid.x, bs[i].centroid.y, bs[i].base + scaled_top(bs[i], opt.roofs)});
  if (bounds.empty()) return out;
  out.centre = {(bounds.lo.x + bounds.hi.x) / 2, (bounds.lo.y + bounds.hi.y) / 2, 0};

  for (uint32_t fid = 0; fid < g.solids.size(); ++fid) {
    const GenSolid& s = g.solids[fid];
    const Building& src = bs[s.members.front()];
    const auto t1 = Clock::now();
    const std::size_t first = c.mesh.indices.size();
    Building b = solid_building(s, bs);
    const Vec3 origin{out.centre.x, out.centre.y, out.centre.z - solid_base(s, bs)};
    if (!s.outlier) b.height *= opt.roofs.body_height_scale;
    out.max_height = std::max(out.max_height, s.keep_roof ? scaled_top(src, opt.roofs) : b.height);
    RoofOutcome roof;
    bool made = false;
    if (!src.landmark.empty() && !src.landmark_tier.empty()) {
      emit_landmark(src, origin, fid, c.mesh);
      made = true;
    }
    if (!made && s.keep_roof && opt.roofs.lod2) made = build_lod2(b, origin, fid, opt.roofs, c.mesh, roof);
    if (!made) extrude_or_hull(b, origin, fid, c.mesh);
    const auto t2 = Clock::now();
    out.stats.model_ms += ms_between(t1, t2);
    derive_edges(c.mesh, first, opt.edges, c.edges);
    out.stats.derive_ms += ms_between(t2, Clock::now());
    FeatureRow row;
    row.source_id = b.source_id;
    row.name = s.outlier ? src.name : "";
    row.building = b.building;
    row.roof_shape = s.keep_roof ? src.roof.shape : "";
    row.roof_colour = s.keep_roof ? src.roof.colour : "";
    row.height = static_cast<float>(s.height);
    row.levels = s.outlier ? static_cast<int16_t>(src.levels) : -1;
    row.members = member_ids(s.members, bs);
    row.member_count = static_cast<uint32_t>(s.members.size());
    row.landmark = src.landmark_tier;
    c.features.push_back(std::move(row));
  }
  finish_tile(c, opt, out.stats);
  // model ms of the generalized tile count as generalization (report.json timings_ms.generalize)
  out.stats.model_ms += gen_ms;
  out.geometric_error = std::max({g.error_xy, g.error_z, landmark_error});

  g.solid_count = g.solids.size();
  g.solids.clear();
  return out;
}

}  // namespace merian
