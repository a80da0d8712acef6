// Landmarks (--landmarks FILE.city.json): a detailed LoD2/LoD3 model of a
// building — a cathedral, a tower — replaces what the tiler would generate
// from its footprint (docs/tile-format.md, fallback `landmark`). Its own surfaces go
// into the tile, triangulated, tagged ground/wall/roof.
//
//  - Which objects: every top-level CityObject (no parents) of type Building,
//    Bridge, Tunnel, OtherConstruction or GenericCityObject, with the surfaces
//    of its children (BuildingParts, installations) — one landmark each; of
//    the object and its descendants only the geometries of the highest LoD
//    (≤ 3) present are taken.
//  - Surfaces: semantic types where the file has them (RoofSurface roof,
//    GroundSurface ground, the rest wall); without semantics by the face normal
//    (docs/tile-format.md's rule: n.z > 0.3 roof, < −0.3 ground, else wall).
//    Each face is triangulated (CGAL CDT, holes kept) in the plane of its
//    dominant normal axis, triangles facing the way the face does (CityJSON
//    orients solid faces outwards).
//  - Heights: z above the landmark's lowest vertex (the tiler has no terrain).
//  - Matching: the building whose source id equals the landmark's id; else the
//    one whose footprint overlaps the landmark's ground most (overlap
//    estimated on a grid of ~400 samples over the ground polygons). It keeps
//    its row (source id, name, tags) and takes the landmark's mesh, height
//    and convex hull footprint (for bounds and partition), fallback
//    `landmark`. Other buildings lying at least half under the landmark lose
//    their geometry (`replaced_by_landmark`), as outlines represented by
//    parts do. No overlap: the landmark becomes a building "landmark/<id>".
//  - Panoramic height scales do not apply to landmarks: they are measured.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

#include "geometry2d.h"
#include "merian/cityjson.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

bool landmark_type(const std::string& t) {
  return t == "Building" || t == "Bridge" || t == "Tunnel" || t == "OtherConstruction" || t == "GenericCityObject";
}

// Triangulates one planar-ish face (outer + holes, root frame) into `lm`.
void triangulate_face(const std::vector<std::vector<Vec3>>& rings, Surface kind, bool semantic, Landmark& lm) {
  const auto& outer = rings[0];
  Vec3 n;  // Newell
  for (std::size_t i = 0; i < outer.size(); ++i) {
    const Vec3& p = outer[i];
    const Vec3& q = outer[(i + 1) % outer.size()];
    n.x += (p.y - q.y) * (p.z + q.z), n.y += (p.z - q.z) * (p.x + q.x), n.z += (p.x - q.x) * (p.y + q.y);
  }
  const double len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  if (!(len > 1e-12)) return;  // degenerate face
  if (!semantic) kind = n.z / len > 0.3 ? Surface::roof : n.z / len < -0.3 ? Surface::ground : Surface::wall;
  // drop the dominant axis: (x, y) for z, (y, z) for x, (z, x) for y keep a
  // right-handed projection, so CCW there means the normal's sign on that axis
  const double ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
  const int k = az >= ax && az >= ay ? 2 : ax >= ay ? 0 : 1;
  const double sign = k == 2 ? n.z : k == 0 ? n.x : n.y;
  auto proj = [k](const Vec3& p) { return k == 2 ? Vec2{p.x, p.y} : k == 0 ? Vec2{p.y, p.z} : Vec2{p.z, p.x}; };
  Polygon poly;
  std::vector<Vec3> all;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    Ring ring;
    for (const Vec3& p : rings[r]) ring.push_back(proj(p)), all.push_back(p);
    (r == 0 ? poly.outer : poly.holes.emplace_back()) = std::move(ring);
  }
  std::vector<uint32_t> tris;
  triangulate_polygon(poly, tris);  // CCW in the projection; vertices CGAL added (crossings) are skipped
  for (std::size_t i = 0; i + 2 < tris.size(); i += 3) {
    uint32_t a = tris[i], b = tris[i + 1], c = tris[i + 2];
    if (a >= all.size() || b >= all.size() || c >= all.size()) continue;
    if (sign < 0) std::swap(b, c);
    lm.triangles.insert(lm.triangles.end(), {all[a], all[b], all[c]});
    lm.surfaces.push_back(static_cast<uint8_t>(kind));
  }
}

// The object and its descendants (depth-bounded: a cycle in a broken file).
void family(const CityObject& o, const std::map<std::string, const CityObject*>& byid,
            std::vector<const CityObject*>& out, int depth = 0) {
  out.push_back(&o);
  if (depth > 8) return;
  for (const auto& c : o.children)
    if (auto it = byid.find(c); it != byid.end()) family(*it->second, byid, out, depth + 1);
}

// Surfaces of the highest LoD present in the family only: a Building's own
// LoD1 block and its parts' LoD3 surfaces would otherwise overlap.
void collect(const CityObject& o, const std::map<std::string, const CityObject*>& byid,
             std::vector<std::pair<const CitySurface*, bool>>& out) {
  std::vector<const CityObject*> all;
  family(o, byid, all);
  double best = -1;
  for (const CityObject* x : all)
    if (!x->surfaces.empty()) best = std::max(best, std::atof(x->lod.c_str()));
  for (const CityObject* x : all)
    if (!x->surfaces.empty() && std::atof(x->lod.c_str()) == best)
      for (const auto& s : x->surfaces) out.emplace_back(&s, x->has_semantics);
}

bool inside(const std::vector<Polygon>& polys, const Vec2& q) {
  for (const auto& p : polys) {
    if (!geo2::inside(p.outer, q)) continue;
    if (std::none_of(p.holes.begin(), p.holes.end(), [&](const Ring& h) { return geo2::inside(h, q); })) return true;
  }
  return false;
}

}  // namespace

Result<std::vector<Landmark>> read_landmarks(const std::string& path, const Frame& frame) {
  using R = Result<std::vector<Landmark>>;
  auto model = read_cityjson_model(path, 3.9);
  if (!model.ok()) return R::failure("--landmarks " + model.errors.front());
  std::map<std::string, const CityObject*> byid;
  for (const auto& o : model.value->objects) byid[o.id] = &o;
  std::vector<Landmark> out;
  R res;
  for (const auto& o : model.value->objects) {
    if (!o.parents.empty() || !landmark_type(o.type)) continue;
    std::vector<std::pair<const CitySurface*, bool>> surfaces;
    collect(o, byid, surfaces);
    Landmark lm;
    lm.id = o.id;
    // to the root frame; z above the lowest vertex
    std::vector<std::vector<std::vector<Vec3>>> faces;
    double zmin = 1e300, zmax = -1e300;
    Ring pts;
    for (const auto& [s, semantic] : surfaces) {
      auto& face = faces.emplace_back();
      for (const auto& r : s->rings) {
        LonLatRing ll;
        for (const auto& v : r) ll.push_back({v.lon, v.lat}), zmin = std::min(zmin, v.z), zmax = std::max(zmax, v.z);
        Ring xy;
        to_enu(frame, ll, xy);
        auto& ring = face.emplace_back();
        for (std::size_t i = 0; i < xy.size(); ++i) ring.push_back({xy[i].x, xy[i].y, r[i].z}), pts.push_back(xy[i]);
      }
    }
    if (pts.size() < 3) {
      res.warnings.push_back("landmark '" + o.id + "': no surfaces at LoD ≤ 3, left out");
      continue;
    }
    for (std::size_t f = 0; f < faces.size(); ++f) {
      auto& face = faces[f];
      if (face.empty() || face[0].size() < 3) continue;
      for (auto& ring : face)
        for (auto& p : ring) p.z -= zmin;
      triangulate_face(face, surfaces[f].first->kind, surfaces[f].second, lm);
      if (surfaces[f].first->kind == Surface::ground && surfaces[f].second) {
        Polygon g;
        for (std::size_t r = 0; r < face.size(); ++r) {
          Ring xy;
          for (const auto& p : face[r]) xy.push_back({p.x, p.y});
          (r == 0 ? g.outer : g.holes.emplace_back()) = std::move(xy);
        }
        lm.ground.push_back(std::move(g));
      }
    }
    lm.hull = geo2::convex_hull(pts);
    if (lm.ground.empty()) lm.ground.push_back({lm.hull, {}});
    lm.height = zmax - zmin;
    if (lm.triangles.empty()) {
      res.warnings.push_back("landmark '" + o.id + "': no face could be triangulated, left out");
      continue;
    }
    out.push_back(std::move(lm));
  }
  res.value = std::move(out);
  return res;
}

LandmarkStats apply_landmarks(std::vector<Landmark> landmarks, std::vector<Building>& buildings) {
  LandmarkStats st;
  auto bbox = [](const Ring& r, double& x0, double& y0, double& x1, double& y1) {
    for (const auto& v : r) x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
  };
  std::vector<Building> added;
  for (Landmark& lm : landmarks) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    bbox(lm.hull, x0, y0, x1, y1);
    long primary = -1;
    bool by_id = false;
    for (std::size_t i = 0; i < buildings.size() && primary < 0; ++i)
      if (buildings[i].source_id == lm.id && buildings[i].landmark.empty()) primary = static_cast<long>(i), by_id = true;
    // overlap per candidate (bounding boxes meet), by grid samples over the landmark's ground
    std::vector<std::pair<std::size_t, double>> cand;
    for (std::size_t i = 0; i < buildings.size(); ++i) {
      const Building& b = buildings[i];
      if (b.footprint.empty() || !b.landmark.empty()) continue;
      double bx0 = 1e300, by0 = 1e300, bx1 = -1e300, by1 = -1e300;
      for (const auto& p : b.footprint) bbox(p.outer, bx0, by0, bx1, by1);
      if (bx0 <= x1 && x0 <= bx1 && by0 <= y1 && y0 <= by1) cand.emplace_back(i, 0.0);
    }
    const double area = std::max(1e-6, std::fabs(geo2::signed_area(lm.hull)));
    const double step = std::clamp(std::sqrt(area / 400), 0.1, 2.0);
    for (double y = y0 + step / 2; y < y1; y += step)
      for (double x = x0 + step / 2; x < x1; x += step) {
        if (!inside(lm.ground, {x, y})) continue;
        for (auto& [i, a] : cand)
          if (inside(buildings[i].footprint, {x, y})) a += step * step;
      }
    if (primary < 0) {
      double best = 0;
      for (const auto& [i, a] : cand)
        if (a > best) best = a, primary = static_cast<long>(i);
    }
    for (const auto& [i, a] : cand) {
      Building& b = buildings[i];
      if (static_cast<long>(i) == primary || a < 0.5 * b.area) continue;
      b.footprint.clear();
      b.fallbacks.emplace_back("replaced_by_landmark");
      ++st.replaced;
    }
    Building fresh;
    Building& b = primary >= 0 ? buildings[primary] : fresh;
    if (primary < 0) {
      fresh.source_id = "landmark/" + lm.id;
      fresh.building = "yes";
    }
    b.footprint = {{lm.hull, {}}};
    if (geo2::signed_area(b.footprint[0].outer) < 0) std::reverse(b.footprint[0].outer.begin(), b.footprint[0].outer.end());
    b.area = std::fabs(geo2::signed_area(lm.hull));
    b.centroid = geo2::centroid(lm.hull);
    b.height = lm.height, b.min_height = 0;
    b.landmark = std::move(lm.triangles);
    b.landmark_surfaces = std::move(lm.surfaces);
    b.fallbacks.emplace_back("landmark");
    ++st.placed;
    (primary < 0 ? st.added : by_id ? st.by_id : st.by_overlap)++;
    if (primary < 0) added.push_back(std::move(fresh));
  }
  if (!added.empty()) {
    std::move(added.begin(), added.end(), std::back_inserter(buildings));
    std::stable_sort(buildings.begin(), buildings.end(), [](const Building& a, const Building& b) { return a.source_id < b.source_id; });
  }
  return st;
}

}  // namespace merian

namespace merian {

void emit_landmark(const Building& b, const Vec3& origin, uint32_t fid, Mesh& mesh) {
  const std::size_t v0 = mesh.vertex_count();
  if (mesh.surfaces.size() != v0) mesh.surfaces.assign(v0, static_cast<uint8_t>(Surface::wall));
  for (std::size_t t = 0; t + 2 < b.landmark.size(); t += 3) {
    // glTF y up: (east, up, -north) relative to the tile centre (a rotation: CCW stays CCW)
    Vec3 g[3];
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = b.landmark[t + k];
      g[k] = {p.x - origin.x, p.z - origin.z, -(p.y - origin.y)};
    }
    const Vec3 u{g[1].x - g[0].x, g[1].y - g[0].y, g[1].z - g[0].z}, v{g[2].x - g[0].x, g[2].y - g[0].y, g[2].z - g[0].z};
    Vec3 n{u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
    const double len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    if (!(len > 1e-12)) continue;  // sliver: nothing to draw
    n = {n.x / len, n.y / len, n.z / len};
    const uint32_t base = static_cast<uint32_t>(mesh.vertex_count());
    for (int k = 0; k < 3; ++k) {
      mesh.positions.insert(mesh.positions.end(), {float(g[k].x), float(g[k].y), float(g[k].z)});
      mesh.normals.insert(mesh.normals.end(), {float(n.x), float(n.y), float(n.z)});
      mesh.feature_ids.push_back(fid);
      mesh.surfaces.push_back(b.landmark_surfaces[t / 3]);
      mesh.indices.push_back(base + k);
    }
  }
}

}  // namespace merian
