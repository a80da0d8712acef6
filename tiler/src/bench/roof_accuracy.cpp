// Roof accuracy against LoD2 ground truth (roof_accuracy.h).
//
// Methods (each one roof per part, everything else as the tiler does it):
//   skeleton             the normal chain of build_lod2 (closed forms for
//                        skillion/pyramidal/convex gable, else the straight
//                        skeleton, then simplified skeleton, then flat);
//   skeleton_simplified  RoofOptions::force_method: the footprint simplified
//                        (Douglas–Peucker, `tolerance`) before that chain;
//   flat                 force_method "flat": a flat roof at the building's
//                        height (the ridge), where the fallback puts it;
//   plausible            roof:shape removed, --default-roof plausible: what
//                        the tiler guesses from an OSM-like footprint alone;
//   skeleton_across      diagnostic: the normal chain with roof:orientation=across
//                        (gable ridges across the longest edge everywhere, party
//                        walls or not — Dutch row houses are deep and narrow): how
//                        close the party-wall rule comes to always turning it.
// roofType 1130 (combination) and unknown codes give no roof:shape; the
// skeleton methods then ask for "hipped" (the generic skeleton roof) so they
// build a pitched roof where the truth has one.
//
// Sampling: cell centres of a `grid` lattice inside the (repaired) footprint.
// Truth z: the highest RoofSurface plane over the point (vertical faces are
// skipped); samples without a truth roof are not counted (the model's roof
// need not cover its ground polygon exactly). Ours: the highest of our roof
// triangles (Mesh::surfaces == roof) over the point; where there is none
// (a simplified footprint cut the corner) z = 0, the ground — a missing roof
// is an error of the building's height — and the sample counts as missing.
#include "roof_accuracy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "../model/geometry2d.h"
#include "merian/cityjson.h"

namespace merian::bench {
namespace {

using json = nlohmann::json;

bool inside(const Polygon& p, const Vec2& q) {
  if (!geo2::inside(p.outer, q)) return false;
  for (const auto& h : p.holes)
    if (geo2::inside(h, q)) return false;
  return true;
}

double num(const Tags& t, const char* k, bool& ok) {
  const std::string* v = t.find(k);
  ok = v != nullptr;
  return ok ? std::atof(v->c_str()) : 0;
}

const char* roof_type_name(const std::string& code) {
  static const std::map<std::string, const char*> names = {
      {"1000", "flat"}, {"1010", "monopitch"}, {"1020", "dual-pent"}, {"1030", "gabled"}, {"1040", "hipped"},
      {"1050", "half-hipped"}, {"1060", "mansard"}, {"1070", "pavilion"}, {"1080", "cone"}, {"1090", "copula"},
      {"1100", "sawtooth"}, {"1110", "arch"}, {"1120", "pyramidal broach"}, {"1130", "combination"}};
  auto it = names.find(code);
  return it == names.end() ? "unknown" : it->second;
}

struct Tri {
  Vec3 a, b, c;
  double x0, y0, x1, y1;
};

// Highest z of the triangles over (x, y); false if none.
bool z_of(const std::vector<Tri>& tris, double x, double y, double& z) {
  bool hit = false;
  for (const Tri& t : tris) {
    if (x < t.x0 || x > t.x1 || y < t.y0 || y > t.y1) continue;
    const double d = (t.b.y - t.c.y) * (t.a.x - t.c.x) + (t.c.x - t.b.x) * (t.a.y - t.c.y);
    if (std::fabs(d) < 1e-12) continue;
    const double l1 = ((t.b.y - t.c.y) * (x - t.c.x) + (t.c.x - t.b.x) * (y - t.c.y)) / d;
    const double l2 = ((t.c.y - t.a.y) * (x - t.c.x) + (t.a.x - t.c.x) * (y - t.c.y)) / d;
    const double l3 = 1 - l1 - l2;
    constexpr double eps = -1e-9;
    if (l1 < eps || l2 < eps || l3 < eps) continue;
    const double zz = l1 * t.a.z + l2 * t.b.z + l3 * t.c.z;
    if (!hit || zz > z) z = zz, hit = true;
  }
  return hit;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(q * v.size()));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

json stats(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return {{"n", v.size()}, {"median", quantile(v, 0.5)}, {"p90", quantile(v, 0.9)},
          {"mean", v.empty() ? NAN : sum / v.size()}};
}

}  // namespace

std::string RoofMethod::label() const {
  if (name != "skeleton_simplified") return name;
  char buf[64];
  std::snprintf(buf, sizeof buf, "skeleton_simplified %gm", tolerance);
  return buf;
}

Result<Dataset> load_truth(const std::string& path, const AccuracyOptions& opt) {
  auto src = read_cityjson(path);
  if (!src.ok()) return Result<Dataset>::failure(src.errors.front());
  auto model = read_cityjson_model(path);
  if (!model.ok()) return Result<Dataset>::failure(model.errors.front());
  std::map<std::string, const CityObject*> objects;
  for (const auto& o : model.value->objects) objects[o.id] = &o;
  const Frame frame = make_frame(*src.value);
  Dataset data;
  Counters invalid;
  // party walls as the tiler finds them: over every footprint the run builds
  std::vector<Building> built;
  for (const SourceBuilding& sb : src.value->buildings) {
    if (opt.parts_only && !sb.is_part) continue;
    const auto it = objects.find(sb.source_id);
    if (it == objects.end() || it->second->surfaces.empty()) continue;
    built.push_back(build_building(sb, frame, RepairOptions{}, HeightOptions{}, invalid));
  }
  find_party_walls(built);
  std::size_t next = 0;  // the same objects in the same order
  for (const SourceBuilding& sb : src.value->buildings) {
    if (opt.parts_only && !sb.is_part) continue;
    const auto it = objects.find(sb.source_id);
    if (it == objects.end() || it->second->surfaces.empty()) continue;  // outlines made of parts
    Truth t;
    t.building = std::move(built[next++]);
    if (t.building.footprint.empty()) { ++data.no_footprint; continue; }
    if (const std::string* rt = sb.tags.find("roofType")) t.roof_type = *rt;
    // the ground the producer measured the relative heights from, so that a
    // different ground estimate does not show up as roof error
    bool a = false, r = false, e = false;
    const double abs_ridge = num(sb.tags, "AbsoluteRidgeHeight", a), rel_ridge = num(sb.tags, "RelativeRidgeHeight", r);
    const double ele = num(sb.tags, "ele", e);
    const double ground = a && r ? abs_ridge - rel_ridge : ele;
    for (const CitySurface& s : it->second->surfaces) {
      if (s.kind != Surface::roof || s.rings.empty() || s.rings[0].size() < 3) continue;
      TruthFace f;
      std::vector<Vec3> outer3;
      for (std::size_t k = 0; k < s.rings.size(); ++k) {
        LonLatRing ll;
        for (const auto& v : s.rings[k]) ll.push_back({v.lon, v.lat});
        Ring xy;
        to_enu(frame, ll, xy);
        if (k == 0) {
          for (std::size_t i = 0; i < xy.size(); ++i) outer3.push_back({xy[i].x, xy[i].y, s.rings[0][i].z - ground});
          f.poly.outer = std::move(xy);
        } else {
          f.poly.holes.push_back(std::move(xy));
        }
      }
      // Newell's normal: robust for slightly non-planar rings
      Vec3 n, c;
      for (std::size_t i = 0; i < outer3.size(); ++i) {
        const Vec3& p = outer3[i];
        const Vec3& q = outer3[(i + 1) % outer3.size()];
        n.x += (p.y - q.y) * (p.z + q.z), n.y += (p.z - q.z) * (p.x + q.x), n.z += (p.x - q.x) * (p.y + q.y);
        c.x += p.x / outer3.size(), c.y += p.y / outer3.size(), c.z += p.z / outer3.size();
      }
      if (n.z < 0) n = {-n.x, -n.y, -n.z};
      const double len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
      if (len <= 0 || n.z < 0.05 * len) continue;  // vertical: no z over any point
      f.n = n;
      f.d = n.x * c.x + n.y * c.y + n.z * c.z;
      t.roof.push_back(std::move(f));
    }
    if (t.roof.empty()) {
      ++data.no_roof;
    } else {
      data.party_walls += t.building.roof.party_ridge.x != 0 || t.building.roof.party_ridge.y != 0;
      data.parts.push_back(std::move(t));
    }
  }
  return Result<Dataset>::success(std::move(data));
}

MethodScores score_method(const Dataset& data, const RoofMethod& m, const AccuracyOptions& opt) {
  MethodScores out;
  out.method = m;
  RoofOptions ro;
  ro.skeleton_workers = opt.skeleton_workers;
  if (m.name == "flat") ro.force_method = "flat";
  if (m.name == "skeleton_simplified") ro.force_method = "skeleton_simplified", ro.simplify_tolerance = m.tolerance;
  if (m.name == "plausible") ro.default_shape = "plausible";
  for (const Truth& t : data.parts) {
    Building b = t.building;
    if (m.name == "skeleton_across") b.roof.orientation = "across";
    if (m.name == "plausible") b.roof.shape.clear();
    else if (b.roof.shape.empty() && t.roof_type != "1000") b.roof.shape = "hipped";
    BuildingScore s;
    s.id = b.source_id;
    s.roof_type = t.roof_type;
    Mesh mesh;
    RoofOutcome oc;
    const Vec3 origin{b.centroid.x, b.centroid.y, 0};
    const auto t0 = std::chrono::steady_clock::now();
    s.ok = build_lod2(b, origin, 0, ro, mesh, oc);
    s.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    s.method = s.ok ? oc.method : "failed";
    std::vector<Tri> tris;
    for (std::size_t i = 0; s.ok && i + 2 < mesh.indices.size(); i += 3) {
      const uint32_t* ix = &mesh.indices[i];
      if (mesh.surfaces.size() != mesh.vertex_count() || mesh.surfaces[ix[0]] != uint8_t(Surface::roof) ||
          mesh.surfaces[ix[1]] != uint8_t(Surface::roof) || mesh.surfaces[ix[2]] != uint8_t(Surface::roof))
        continue;
      Vec3 v[3];
      for (int k = 0; k < 3; ++k) {  // glTF (east, up, -north) → ENU
        const float* p = &mesh.positions[3 * ix[k]];
        v[k] = {p[0] + origin.x, -p[2] + origin.y, p[1]};
      }
      tris.push_back({v[0], v[1], v[2], std::min({v[0].x, v[1].x, v[2].x}), std::min({v[0].y, v[1].y, v[2].y}),
                      std::max({v[0].x, v[1].x, v[2].x}), std::max({v[0].y, v[1].y, v[2].y})});
    }
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& p : b.footprint)
      for (const auto& v : p.outer) x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    const Building& given = t.building;  // the real footprint, not the simplified one
    double sum2 = 0;
    long n = 0, missing = 0;
    for (double y = std::floor(y0 / opt.grid) * opt.grid + opt.grid / 2; y < y1; y += opt.grid)
      for (double x = std::floor(x0 / opt.grid) * opt.grid + opt.grid / 2; x < x1; x += opt.grid) {
        const Vec2 q{x, y};
        if (std::none_of(given.footprint.begin(), given.footprint.end(), [&](const Polygon& p) { return inside(p, q); })) continue;
        bool truth = false;
        double zt = 0;
        for (const TruthFace& f : t.roof) {
          if (!inside(f.poly, q)) continue;
          const double z = (f.d - f.n.x * x - f.n.y * y) / f.n.z;
          if (!truth || z > zt) zt = z, truth = true;
        }
        if (!truth) continue;
        double zo = 0;
        if (!z_of(tris, x, y, zo)) zo = 0, ++missing;
        sum2 += (zo - zt) * (zo - zt), ++n;
      }
    if (n == 0) { ++out.no_samples; continue; }  // smaller than a grid cell
    s.rmse = std::sqrt(sum2 / n);
    s.missing = double(missing) / n;
    out.buildings.push_back(std::move(s));
  }
  return out;
}

double median_rmse(const MethodScores& s, bool non_flat_only) {
  std::vector<double> v;
  for (const auto& b : s.buildings)
    if (b.ok && (!non_flat_only || b.roof_type != "1000")) v.push_back(b.rmse);
  return quantile(v, 0.5);
}

nlohmann::json summarise(const MethodScores& s) {
  std::vector<double> all, non_flat, ms, ms_non_flat, missing;
  std::map<std::string, std::vector<double>> by_type;
  std::map<std::string, long> outcomes;
  long failures = 0, tp = 0, fp = 0, fn = 0, tn = 0;
  double total_ms = 0;
  for (const auto& b : s.buildings) {
    ms.push_back(b.ms), total_ms += b.ms;
    if (b.roof_type != "1000") ms_non_flat.push_back(b.ms);
    outcomes[b.method]++;
    if (!b.ok) { ++failures; continue; }
    all.push_back(b.rmse), missing.push_back(b.missing);
    if (b.roof_type != "1000") non_flat.push_back(b.rmse);
    by_type[b.roof_type].push_back(b.rmse);
    // pitched vs flat: meaningful for "plausible" (the others are told the shape)
    const bool truth_pitched = b.roof_type != "1000", ours_pitched = b.method != "flat";
    (truth_pitched ? (ours_pitched ? tp : fn) : (ours_pitched ? fp : tn))++;
  }
  json types = json::object();
  for (const auto& [code, v] : by_type) {
    json j = stats(v);
    j["name"] = roof_type_name(code);
    types[code.empty() ? "none" : code] = j;
  }
  double mean_missing = 0;
  for (double x : missing) mean_missing += x / std::max<std::size_t>(1, missing.size());
  const long n = tp + fp + fn + tn;
  return {{"method", s.method.name},
          {"label", s.method.label()},
          {"tolerance", s.method.name == "skeleton_simplified" ? json(s.method.tolerance) : json(nullptr)},
          {"buildings", s.buildings.size()},
          {"no_samples", s.no_samples},
          {"failures", failures},
          {"outcomes", outcomes},
          {"ms", {{"median", quantile(ms, 0.5)}, {"p90", quantile(ms, 0.9)}, {"total", total_ms}, {"non_flat_median", quantile(ms_non_flat, 0.5)},
                  {"non_flat_p90", quantile(ms_non_flat, 0.9)}}},
          {"buildings_per_s", total_ms > 0 ? 1000.0 * s.buildings.size() / total_ms : 0.0},
          {"missing_fraction", mean_missing},
          {"pitched_agreement", {{"pitched_as_pitched", tp}, {"flat_as_pitched", fp}, {"pitched_as_flat", fn},
                                 {"flat_as_flat", tn}, {"accuracy", n ? double(tp + tn) / n : 0.0}}},
          {"rmse_m", {{"all", stats(all)}, {"non_flat", stats(non_flat)}, {"by_roof_type", types}}}};
}

}  // namespace merian::bench
