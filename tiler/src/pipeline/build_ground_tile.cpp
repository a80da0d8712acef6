// Ground tiles (docs/tile-format.md "Ground features"): a grid of squares over the
// extent; per square the ground features are clipped to it, overlaps are
// resolved by the class priority of config/ground.json (then by source id,
// so the result does not depend on input order), and what each feature keeps
// is triangulated flat at `lift` above the ground plane, or with a DEM draped
// `lift` above the terrain leaves' surface. Every feature is one
// row with its OSM id; the surface tag of its vertices is its class. Border
// edges are the features' outlines, drawn as edges; the ones along the
// square's border are the clip's, not the feature's, and are left out.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "../generalize/bg.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

namespace bg = boost::geometry;
using bgx::Multi;
using bgx::Poly;

using Clock = std::chrono::steady_clock;

int rank_of(const GroundRules& rules, Surface s) {
  const auto it = std::find(rules.priority.begin(), rules.priority.end(), s);
  return static_cast<int>(it - rules.priority.begin());
}

// m²: pieces (and, draped, their polygons) smaller than this are seams of the overlay
constexpr double kMinArea = 1e-4;

double signed_area(const Polygon& p) {
  double a = 0;
  auto ring = [&](const Ring& r) {
    for (std::size_t i = 0; i < r.size(); ++i) a += r[i].x * r[(i + 1) % r.size()].y - r[(i + 1) % r.size()].x * r[i].y;
  };
  ring(p.outer);
  for (const auto& h : p.holes) ring(h);
  return a / 2;
}

bool overlaps(const Box& b, double x0, double y0, double size) {
  return !b.empty() && b.hi.x >= x0 && b.lo.x <= x0 + size && b.hi.y >= y0 && b.lo.y <= y0 + size;
}

// Flat triangles of `poly` at height z, appended in the glTF frame (x east,
// y up, z south) relative to `o`; false if CGAL could not triangulate it.
bool emit_flat(const Polygon& poly, const Vec3& o, double z, uint32_t fid, Surface cls, Mesh& m, std::vector<uint32_t>& tris) {
  tris.clear();
  triangulate_polygon(poly, tris);
  if (tris.empty()) return false;
  const auto base = static_cast<uint32_t>(m.vertex_count());
  auto put = [&](const Ring& r) {
    for (const auto& v : r) {
      m.positions.insert(m.positions.end(), {static_cast<float>(v.x - o.x), static_cast<float>(z - o.z), static_cast<float>(-(v.y - o.y))});
      m.normals.insert(m.normals.end(), {0.0f, 1.0f, 0.0f});
      m.feature_ids.push_back(fid);
      m.surfaces.push_back(static_cast<uint8_t>(cls));
    }
  };
  put(poly.outer);
  for (const auto& h : poly.holes) put(h);
  for (uint32_t t : tris) m.indices.push_back(base + t);
  return true;
}

// The same polygon draped on the terrain leaves' surface: cut along their
// triangles (triangulate_polygon_cut), so that each triangle lies within one
// of them and, `z` above its corners, follows it exactly; normals the faces'.
bool emit_draped(const Polygon& poly, const Vec3& o, double z, uint32_t fid, Surface cls, const TerrainSurface& drape, Mesh& m,
                 std::vector<uint32_t>& tris) {
  // the overlay's vertices snapped to 1/1024 m (below the tiles' 1 mm
  // quantisation): one that should lie on a grid line or on a diagonal through
  // grid nodes (a square's clip, a feature along the grid) then lies on it, so
  // the cut does not leave a sliver there whose float vertices fall together
  auto snap = [](double v) { return std::round(v * 1024) / 1024; };
  Polygon snapped = poly;
  Box box;
  for (Ring* r : [&] {
         std::vector<Ring*> rs{&snapped.outer};
         for (auto& h : snapped.holes) rs.push_back(&h);
         return rs;
       }())
    for (auto& v : *r) v = {snap(v.x), snap(v.y)}, box.add(Vec3{v.x, v.y, 0});
  // a sliver the snap leaves without area (the overlay's seams) draws nothing
  if (std::fabs(signed_area(snapped)) < kMinArea) return true;
  std::vector<Vec2> pts;
  if (!triangulate_polygon_cut(snapped, surface_edges(drape, box), pts, tris)) return false;
  const auto base = static_cast<uint32_t>(m.vertex_count());
  for (const auto& v : pts) {
    const SurfacePoint s = surface_at(drape, v.x, v.y);
    m.positions.insert(m.positions.end(), {static_cast<float>(v.x - o.x), static_cast<float>(s.z + z - o.z), static_cast<float>(-(v.y - o.y))});
    m.normals.insert(m.normals.end(), {static_cast<float>(s.normal.x), static_cast<float>(s.normal.z), static_cast<float>(-s.normal.y)});
    m.feature_ids.push_back(fid);
    m.surfaces.push_back(static_cast<uint8_t>(cls));
  }
  for (uint32_t t : tris) m.indices.push_back(base + t);
  return true;
}

// Drops the edge pairs of [first, end) whose both ends lie on one side of
// the square (half size `h` around the tile origin): the clip made them.
void drop_clip_edges(const Mesh& m, std::size_t first, double h, EdgeSet& e) {
  const float eps = 1e-3f;
  auto side = [&](uint32_t v, int axis, float at) { return std::abs(m.positions[3 * v + axis] - at) < eps; };
  std::size_t keep = first;
  for (std::size_t i = first; i + 1 < e.lines.size(); i += 2) {
    const uint32_t a = e.lines[i], b = e.lines[i + 1];
    bool clip = false;
    for (int axis : {0, 2})
      for (float at : {static_cast<float>(-h), static_cast<float>(h)})
        clip = clip || (side(a, axis, at) && side(b, axis, at));
    if (clip) continue;
    e.lines[keep] = a, e.lines[keep + 1] = b;
    e.classes[keep / 2] = e.classes[i / 2];
    keep += 2;
  }
  e.lines.resize(keep);
  e.classes.resize(keep / 2);
}

}  // namespace

std::vector<GroundTile> ground_grid(const std::vector<GroundFeature>& features, const Box& extent, double tile_size) {
  std::vector<GroundTile> out;
  if (extent.empty() || features.empty() || !(tile_size > 0)) return out;
  const int nx = std::max(1, static_cast<int>(std::ceil((extent.hi.x - extent.lo.x) / tile_size)));
  const int ny = std::max(1, static_cast<int>(std::ceil((extent.hi.y - extent.lo.y) / tile_size)));
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      GroundTile t{x, y, extent.lo.x + x * tile_size, extent.lo.y + y * tile_size, tile_size, {}};
      for (uint32_t i = 0; i < features.size(); ++i)
        if (overlaps(features[i].bounds, t.x0, t.y0, t.size)) t.features.push_back(i);
      if (!t.features.empty()) out.push_back(std::move(t));
    }
  return out;
}

std::string ground_tile_uri(const GroundTile& t) {
  return "tiles/ground/" + std::to_string(t.x) + "/" + std::to_string(t.y) + ".glb";
}

BuiltTile build_ground_tile(const GroundTile& tile, const std::vector<GroundFeature>& features, const GroundRules& rules,
                            const TilerOptions& opt, const TerrainSurface* drape) {
  const bool draped = drape && !drape->empty();
  // draped: the outlines alone (borders); the seams between terrain triangles
  // inside a feature are creases of the terrain, not of the feature
  EdgeOptions edge_opt = opt.edges;
  if (draped) edge_opt.crease_degrees = edge_opt.roof_crease_degrees = 180;
  BuiltTile out;
  TileContent& c = out.content;
  const auto t0 = Clock::now();
  out.centre = {tile.x0 + tile.size / 2, tile.y0 + tile.size / 2, 0};
  Poly square;
  bgx::to_ring(Ring{{tile.x0, tile.y0}, {tile.x0 + tile.size, tile.y0}, {tile.x0 + tile.size, tile.y0 + tile.size},
                    {tile.x0, tile.y0 + tile.size}},
               square.outer());
  bg::correct(square);

  // higher priority first; within a class by source id (the input order never shows)
  std::vector<uint32_t> order = tile.features;
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const int ra = rank_of(rules, features[a].cls), rb = rank_of(rules, features[b].cls);
    return ra != rb ? ra < rb : features[a].source_id != features[b].source_id ? features[a].source_id < features[b].source_id : a < b;
  });
  Multi covered;
  std::vector<uint32_t> scratch;
  for (uint32_t i : order) {
    const GroundFeature& f = features[i];
    Multi clipped, piece;
    try {
      bg::intersection(bgx::to_bg(f.area), square, clipped);
      if (clipped.empty()) continue;
      if (covered.empty()) piece = clipped;
      else bg::difference(clipped, covered, piece);
      Multi u;
      bg::union_(covered, clipped, u);
      covered = std::move(u);
    } catch (const std::exception&) {
      // Boost.Geometry refuses an input it finds invalid: the feature is left out of
      // this square and counted (report.json ground.left_out), the others still drawn
      out.extra_fallbacks.emplace_back(i, "ground_overlay_failed");
      continue;
    }
    if (bg::area(piece) < kMinArea) continue;  // wholly under higher-priority features
    const auto fid = static_cast<uint32_t>(c.features.size());
    const std::size_t first_index = c.mesh.indices.size(), first_edge = c.edges.lines.size();
    bool any = false;
    for (const Polygon& p : bgx::from_bg(piece)) {
      const bool ok = draped ? emit_draped(p, out.centre, opt.ground.lift, fid, f.cls, *drape, c.mesh, scratch)
                             : emit_flat(p, out.centre, opt.ground.lift, fid, f.cls, c.mesh, scratch);
      if (ok) any = true;
      else out.extra_fallbacks.emplace_back(i, "ground_triangulation_failed");
    }
    if (!any || c.mesh.indices.size() == first_index) continue;
    derive_edges(c.mesh, first_index, edge_opt, c.edges);
    drop_clip_edges(c.mesh, first_edge, tile.size / 2, c.edges);
    FeatureRow row;
    row.source_id = f.source_id;
    row.building = std::string("ground:") + ground_class_name(f.cls);
    c.features.push_back(std::move(row));
  }
  out.stats.model_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  if (c.features.empty()) return out;
  for (std::size_t v = 0; v < c.mesh.vertex_count(); ++v)
    out.bounds.add(Vec3{c.mesh.positions[3 * v] + out.centre.x, -c.mesh.positions[3 * v + 2] + out.centre.y, c.mesh.positions[3 * v + 1]});
  if (!draped) out.bounds.lo.z = 0;
  // no shadow volumes: flat ground casts no shadow; the edge records are derived
  // by the readers from the decoded tile (docs/tile-format.md "MERIAN_npr_edges")
  out.stats.vertices = c.mesh.vertex_count();
  out.stats.triangles = c.mesh.indices.size() / 3;
  out.stats.edges = c.edges.lines.size() / 2;
  return out;
}

}  // namespace merian
