// Stage 9 of pipeline.h: one leaf → its TileContent, fully derived (model,
// edges, edge records, shadow volumes), so that write_glb only encodes. The
// tile frame's origin is the centre of the leaf's footprint bounds, known
// before any mesh is made.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "../model/geometry2d.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

FeatureRow feature_row(const Building& b, const RoofOutcome& roof, const std::string& extra) {
  FeatureRow row;
  row.source_id = b.source_id;
  row.name = b.name;
  row.building = b.building;
  row.roof_shape = b.roof.shape;
  row.roof_colour = b.roof.colour;
  std::vector<std::string> fb = b.fallbacks;
  fb.insert(fb.end(), roof.fallbacks.begin(), roof.fallbacks.end());
  if (!extra.empty()) fb.push_back(extra);
  row.fallbacks = join(fb);
  row.height = static_cast<float>(b.height);
  row.min_height = static_cast<float>(b.min_height);
  row.levels = static_cast<int16_t>(b.levels);
  return row;
}

}  // namespace

BuiltTile build_tile(const TileNode& leaf, const std::vector<Building>& bs, const TilerOptions& opt) {
  BuiltTile out;
  TileContent& c = out.content;
  if (leaf.buildings.empty()) return out;
  Box& bounds = out.bounds;
  for (uint32_t i : leaf.buildings)
    for (const auto& p : bs[i].footprint)
      for (const auto& v : p.outer)
        bounds.add(Vec3{v.x, v.y, bs[i].base + bs[i].min_height * opt.roofs.body_height_scale}),
            bounds.add(Vec3{v.x, v.y, bs[i].base + scaled_top(bs[i], opt.roofs)});
  if (bounds.empty()) bounds.add(Vec3{bs[leaf.buildings[0]].centroid.x, bs[leaf.buildings[0]].centroid.y, 0});
  out.centre = {(bounds.lo.x + bounds.hi.x) / 2, (bounds.lo.y + bounds.hi.y) / 2, 0};

  // 9a model and 9b edges, building by building (feature id = leaf order)
  std::vector<uint32_t> scratch;
  for (uint32_t fid = 0; fid < leaf.buildings.size(); ++fid) {
    const Building& b = bs[leaf.buildings[fid]];
    out.max_height = std::max(out.max_height, scaled_top(b, opt.roofs));
    // the solid is made above z = 0 and stands on its base (docs/tile-format.md "Ground")
    const Vec3 origin{out.centre.x, out.centre.y, out.centre.z - b.base};
    const auto t0 = Clock::now();
    const std::size_t first = c.mesh.indices.size();
    std::string extra;
    RoofOutcome roof;
    bool made = b.footprint.empty();
    if (!made && !b.landmark.empty()) {
      emit_landmark(b, origin, fid, c.mesh);
      made = true;
    }
    if (!made && opt.roofs.lod2) {
      made = build_lod2(b, origin, fid, opt.roofs, c.mesh, roof);
      for (const auto& f : roof.fallbacks) out.extra_fallbacks.emplace_back(leaf.buildings[fid], f);
    }
    if (!made && !extrude_lod1(b, origin, fid, c.mesh, scratch)) {
      // CGAL had to add vertices or lost triangles: the hull always works
      Building hull = b;
      Ring pts;
      for (const auto& p : b.footprint) pts.insert(pts.end(), p.outer.begin(), p.outer.end());
      hull.footprint = {{geo2::convex_hull(pts), {}}};
      extra = "triangulation_convex_hull";
      if (!extrude_lod1(hull, origin, fid, c.mesh, scratch)) extra = "no_geometry";
      out.extra_fallbacks.emplace_back(leaf.buildings[fid], extra);
    }
    const auto t1 = Clock::now();
    out.stats.model_ms += ms_between(t0, t1);
    derive_edges(c.mesh, first, opt.edges, c.edges);
    out.stats.derive_ms += ms_between(t1, Clock::now());
    c.features.push_back(feature_row(b, roof, extra));
    // its entrances, on its ground, for the façades' doors (docs/tile-format.md "Façades")
    if (!b.footprint.empty())
      for (const Vec2& e : b.entrances) {
        c.doors.positions.insert(c.doors.positions.end(), {float(e.x - out.centre.x), float(b.base - out.centre.z), float(out.centre.y - e.y)});
        c.doors.feature_ids.push_back(fid);
      }
  }

  finish_tile(c, opt, out.stats);
  return out;
}

bool entrance_decimetres(double metres, int16_t& out) {
  const double d = std::round(metres * 10);
  if (!(d >= -32767 && d <= 32767)) return false;
  out = static_cast<int16_t>(d);
  return true;
}

std::size_t entrances_to_rows(const Frame& frame, const Vec3& centre, double height_offset, const Mat4& tile, TileContent& c) {
  if (c.doors.positions.empty()) return 0;
  to_tile_frame(frame, centre, height_offset, tile, c.doors);
  std::size_t left_out = 0;
  for (std::size_t k = 0; k < c.doors.feature_ids.size(); ++k) {
    // the column is INT16 decimetres: a door beyond ±3276.7 m of the tile centre (only a
    // tile over 6.5 km wide has one) is left out and counted, never wrapped
    int16_t x, z;
    if (!entrance_decimetres(c.doors.positions[3 * k], x) || !entrance_decimetres(c.doors.positions[3 * k + 2], z)) {
      ++left_out;
      continue;
    }
    auto& e = c.features[c.doors.feature_ids[k]].entrances;
    e.push_back(x), e.push_back(z);
  }
  c.doors = {};
  return left_out;
}

void finish_tile(TileContent& c, const TilerOptions& opt, TileStats& stats) {
  // 9d shadow volumes of the finished tile mesh, for the counts (casters left
  // out are counted; readers derive the volumes and 9c's edge records again
  // from the decoded tile)
  const auto t2 = Clock::now();
  stats.shadow = derive_shadow_volumes(c.mesh, opt.shadows, c.shadow);
  stats.derive_ms += ms_between(t2, Clock::now());
  stats.vertices = c.mesh.vertex_count();
  stats.triangles = c.mesh.indices.size() / 3;
  stats.edges = c.edges.lines.size() / 2;
}

}  // namespace merian
