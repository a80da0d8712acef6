// CityJSON 1.1 / 2.0 reader (spec: https://www.cityjson.org/specs/2.0.1/;
// 1.1 differs only in details this reader does not use).
//
//  - `vertices` are integers: real = v × transform.scale + transform.translate
//    (§ "Transform object", mandatory since 1.1 — a file without it is refused).
//  - `metadata.referenceSystem` is an OGC CRS URL ".../def/crs/EPSG/0/7415"
//    (1.0 files: "urn:ogc:def:crs:EPSG::7415"); the EPSG code is its last number.
//    A compound CRS (7415 = RD New 28992 + NAP 5709) is reprojected by its
//    horizontal part only (GDAL/OGR → WGS84); z stays in the vertical datum,
//    because the tiler wants heights above ground, not ellipsoidal heights.
//  - Per object the geometry with the highest LoD ≤ max_lod is taken: Solid,
//    MultiSolid/CompositeSolid (exterior shells only: interior shells are
//    voids) or MultiSurface/CompositeSurface. GeometryInstance (templates) is
//    not supported and counts as no geometry.
//  - Semantic surfaces (`semantics.values` indexes `semantics.surfaces`):
//    RoofSurface → roof, GroundSurface → ground, everything else → wall.
//
// Buildings (read_cityjson):
//  - Building and BuildingPart objects (extension types "+..." are not
//    read). A BuildingPart is a part
//    (is_part, tag building:part=yes) of its parent; a Building without geometry
//    of its own but with parts gets the parts' footprints as its outline, so
//    apply_building_parts marks it `represented_by_parts`.
//  - footprint: the GroundSurface polygons; without semantics (or without a
//    ground surface) the faces lying at the object's lowest z (within 10 cm).
//  - ground elevation: mean z of the footprint vertices, tag `ele`.
//  - roofType (CityGML 2.0 code list BuildingRoofTypeType, SIG3D
//    https://www.sig3d.org/codelists/citygml/2.0/building/2.0/_AbstractBuilding_roofType.xml)
//    → roof:shape (OSM Simple 3D Buildings values):
//      1000 flat → flat              1070 pavilion → pyramidal
//      1010 monopitch → skillion     1080 cone → cone (the roof builder: pyramidal)
//      1020 dual-pent → skillion     1090 copula → dome (the roof builder: pyramidal)
//        (two offset monopitch planes; one plane is the closest we build)
//      1030 gabled → gabled          1100 sawtooth → sawtooth (→ hipped)
//      1040 hipped → hipped          1110 arch → round (→ gabled)
//      1050 half-hipped → half-hipped  1120 pyramidal broach → pyramidal
//      1060 mansard → mansard (→ hipped)
//      1130 combination of roof forms, and unknown codes → no roof:shape (the
//        --default-roof rule decides)
//    Text values ("gabled", ...) pass through unchanged.
//  - heights (Den Haag / 3D BAG style attributes, metres):
//      height      = RelativeRidgeHeight, else AbsoluteRidgeHeight − ele,
//                    else measuredHeight, else the geometry's max z − ele;
//      roof:height = RelativeRidgeHeight − RelativeEavesHeight (or the
//                    Absolute pair) when positive;
//      building:levels = storeysAboveGround.
//  - no usable geometry → report.json `incomplete` with the reason.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include <cpl_error.h>
#include <ogr_spatialref.h>

#include <nlohmann/json.hpp>

#include "merian/cityjson.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

using json = nlohmann::json;

std::string text_of(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

// The last run of digits of an EPSG reference, 0 if it names no EPSG code.
int epsg_of(const std::string& ref) {
  if (ref.find("EPSG") == std::string::npos) return 0;
  std::size_t end = ref.find_last_of("0123456789");
  if (end == std::string::npos) return 0;
  std::size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(ref[begin - 1]))) --begin;
  return std::atoi(ref.substr(begin, end - begin + 1).c_str());
}

double lod_of(const json& g) {
  const auto it = g.find("lod");
  if (it == g.end()) return 0;
  if (it->is_number()) return it->get<double>();
  if (it->is_string()) return std::atof(it->get<std::string>().c_str());
  return 0;
}

struct Parser {
  const std::vector<LonLatZ>& verts;
  std::string& error;
  std::string object;

  // rings [[i, j, k...], ...] → one surface
  bool surface(const json& rings, const json* sem_value, const json& sem_surfaces, CityObject& o) {
    if (!rings.is_array() || rings.empty()) return fail("a surface without rings");
    CitySurface s;
    if (sem_value && sem_value->is_number_integer()) {
      const auto k = sem_value->get<long>();
      if (k >= 0 && static_cast<std::size_t>(k) < sem_surfaces.size()) {
        const std::string t = sem_surfaces[k].value("type", "");
        s.kind = t == "RoofSurface" ? Surface::roof : t == "GroundSurface" ? Surface::ground : Surface::wall;
      }
    }
    for (const auto& ring : rings) {
      if (!ring.is_array()) return fail("a ring is not an array of vertex indices");
      std::vector<LonLatZ> r;
      r.reserve(ring.size());
      for (const auto& i : ring) {
        if (!i.is_number_integer() || i.get<long>() < 0 || static_cast<std::size_t>(i.get<long>()) >= verts.size())
          return fail("vertex index " + i.dump() + " out of range (" + std::to_string(verts.size()) + " vertices)");
        r.push_back(verts[i.get<std::size_t>()]);
      }
      s.rings.push_back(std::move(r));
    }
    o.surfaces.push_back(std::move(s));
    return true;
  }
  // [surface...] with semantics values [v...] (or null)
  bool surfaces(const json& b, const json* values, const json& sem, CityObject& o) {
    if (!b.is_array()) return fail("boundaries are not an array");
    for (std::size_t i = 0; i < b.size(); ++i) {
      const json* v = values && values->is_array() && i < values->size() ? &(*values)[i] : nullptr;
      if (!surface(b[i], v, sem, o)) return false;
    }
    return true;
  }
  bool geometry(const json& g, CityObject& o) {
    const std::string type = g.value("type", "");
    const json& b = g.contains("boundaries") ? g["boundaries"] : json();
    const json* values = nullptr;
    static const json none = json::array();
    const json* sem = &none;
    if (auto s = g.find("semantics"); s != g.end() && s->is_object()) {
      if (auto v = s->find("values"); v != s->end()) values = &*v;
      if (auto ss = s->find("surfaces"); ss != s->end() && ss->is_array()) sem = &*ss;
      o.has_semantics = true;
    }
    auto at = [](const json* v, std::size_t i) -> const json* {
      return v && v->is_array() && i < v->size() ? &(*v)[i] : nullptr;
    };
    if (!b.is_array()) return fail(type + " without boundaries");
    if (type == "MultiSurface" || type == "CompositeSurface") return surfaces(b, values, *sem, o);
    if (type == "Solid") return b.empty() || surfaces(b[0], at(values, 0), *sem, o);  // shell 0 = exterior
    if (type == "MultiSolid" || type == "CompositeSolid") {
      for (std::size_t i = 0; i < b.size(); ++i)
        if (b[i].is_array() && !b[i].empty() && !surfaces(b[i][0], at(at(values, i), 0), *sem, o)) return false;
      return true;
    }
    return true;  // GeometryInstance, points, lines: nothing usable
  }
  bool fail(const std::string& why) {
    error = "CityObject '" + object + "': " + why;
    return false;
  }
};

}  // namespace

bool is_cityjson(const std::string& path) {
  auto ends = [&](const std::string& e) {
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".city.json")) return true;
  if (!ends(".json")) return false;
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const auto t = head.find("\"CityJSON\"");
  return t != std::string::npos && head.rfind("\"type\"", t) != std::string::npos;
}

Result<CityModel> read_cityjson_model(const std::string& path, double max_lod) {
  using R = Result<CityModel>;
  json j;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) return R::failure(path + ": cannot open");
    try {
      in >> j;
    } catch (const std::exception& e) {
      return R::failure(path + ": not JSON (" + e.what() + ")");
    }
  }
  if (!j.is_object() || j.value("type", "") != "CityJSON") return R::failure(path + ": not CityJSON (no \"type\": \"CityJSON\")");
  CityModel m;
  m.version = j.contains("version") && j["version"].is_string() ? j["version"].get<std::string>() : "";
  if (m.version.rfind("1.1", 0) != 0 && m.version.rfind("2.0", 0) != 0)
    return R::failure(path + ": CityJSON version '" + m.version + "' is not supported (1.1 or 2.0)");
  const json* tr = j.contains("transform") ? &j["transform"] : nullptr;
  if (!tr || !tr->is_object() || !(*tr)["scale"].is_array() || (*tr)["scale"].size() != 3 || !(*tr)["translate"].is_array() ||
      (*tr)["translate"].size() != 3)
    return R::failure(path + ": no valid \"transform\" (scale, translate), mandatory since CityJSON 1.1");
  const json* md = j.contains("metadata") ? &j["metadata"] : nullptr;
  const std::string ref = md && md->is_object() && md->contains("referenceSystem") && (*md)["referenceSystem"].is_string()
                              ? (*md)["referenceSystem"].get<std::string>()
                              : "";
  if (ref.empty()) return R::failure(path + ": no metadata.referenceSystem: cannot place the city model");
  m.epsg = epsg_of(ref);
  OGRSpatialReference src, wgs84;
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const OGRErr imported = m.epsg > 0 ? src.importFromEPSG(m.epsg) : OGRERR_FAILURE;
  CPLPopErrorHandler();
  if (imported != OGRERR_NONE) return R::failure(path + ": unknown CRS '" + ref + "'");
  if (src.IsCompound()) src.StripVertical();
  src.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&src, &wgs84));
  if (!ct) return R::failure(path + ": no transformation from EPSG:" + std::to_string(m.epsg) + " to WGS84");

  // vertices: dequantise, then one batch reprojection
  const json& jv = j.contains("vertices") ? j["vertices"] : json();
  if (!jv.is_array()) return R::failure(path + ": no \"vertices\" array");
  double scale[3], translate[3];
  for (int k = 0; k < 3; ++k) {
    if (!(*tr)["scale"][k].is_number() || !(*tr)["translate"][k].is_number()) return R::failure(path + ": transform is not numeric");
    scale[k] = (*tr)["scale"][k].get<double>(), translate[k] = (*tr)["translate"][k].get<double>();
  }
  std::vector<double> xs(jv.size()), ys(jv.size());
  std::vector<LonLatZ> verts(jv.size());
  for (std::size_t i = 0; i < jv.size(); ++i) {
    const json& v = jv[i];
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      return R::failure(path + ": vertex " + std::to_string(i) + " is not [x, y, z]");
    xs[i] = v[0].get<double>() * scale[0] + translate[0];
    ys[i] = v[1].get<double>() * scale[1] + translate[1];
    verts[i].z = v[2].get<double>() * scale[2] + translate[2];
    // a huge scale or value overflows to infinity: name the vertex, not the reprojection
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i]) || !std::isfinite(verts[i].z))
      return R::failure(path + ": vertex " + std::to_string(i) + " is not finite after the transform (scale × value + translate)");
  }
  std::vector<int> ok(jv.size(), 0);
  if (!xs.empty() && !ct->Transform(xs.size(), xs.data(), ys.data(), nullptr, ok.data()))
    return R::failure(path + ": reprojection from EPSG:" + std::to_string(m.epsg) + " failed");
  for (std::size_t i = 0; i < verts.size(); ++i) {
    if (!ok[i]) return R::failure(path + ": vertex " + std::to_string(i) + " cannot be reprojected to WGS84");
    verts[i].lon = xs[i], verts[i].lat = ys[i];
  }

  const json& objs = j.contains("CityObjects") ? j["CityObjects"] : json();
  if (!objs.is_object()) return R::failure(path + ": no \"CityObjects\" object");
  std::string error;
  Parser p{verts, error, ""};
  for (const auto& [id, jo] : objs.items()) {
    CityObject o;
    o.id = id;
    p.object = id;
    if (!jo.is_object()) return R::failure(path + ": " + (p.fail("not an object"), error));
    o.type = jo.value("type", "");
    for (const char* k : {"parents", "children"})
      if (auto it = jo.find(k); it != jo.end() && it->is_array())
        for (const auto& x : *it)
          if (x.is_string()) (k[0] == 'p' ? o.parents : o.children).push_back(x.get<std::string>());
    if (auto a = jo.find("attributes"); a != jo.end() && a->is_object())
      for (const auto& [k, v] : a->items())
        if (!v.is_null()) o.attributes.items.emplace_back(k, text_of(v));
    if (auto g = jo.find("geometry"); g != jo.end() && g->is_array()) {
      const json* best = nullptr;
      for (const auto& x : *g) {
        if (!x.is_object()) continue;
        const std::string t = x.value("type", "");
        if (t != "Solid" && t != "MultiSolid" && t != "CompositeSolid" && t != "MultiSurface" && t != "CompositeSurface") continue;
        if (lod_of(x) <= max_lod + 1e-9 && (!best || lod_of(x) > lod_of(*best))) best = &x;
      }
      if (best) {
        o.lod = best->contains("lod") ? text_of((*best)["lod"]) : "";
        if (!p.geometry(*best, o)) return R::failure(path + ": " + error);
      }
    }
    m.objects.push_back(std::move(o));
  }
  return R::success(std::move(m));
}

namespace {

// roofType code (CityGML 2.0 code list, see the table above) → roof:shape; "" for none.
std::string roof_shape_of(const std::string& code) {
  static const std::map<std::string, std::string> table = {
      {"1000", "flat"},      {"1010", "skillion"},  {"1020", "skillion"},    {"1030", "gabled"},
      {"1040", "hipped"},    {"1050", "half-hipped"}, {"1060", "mansard"},   {"1070", "pyramidal"},
      {"1080", "cone"},      {"1090", "dome"},      {"1100", "sawtooth"},    {"1110", "round"},
      {"1120", "pyramidal"}, {"1130", ""}};
  if (auto it = table.find(code); it != table.end()) return it->second;
  if (!code.empty() && std::isdigit(static_cast<unsigned char>(code[0]))) return "";  // unknown code (e.g. 9999)
  return code;
}

bool number(const Tags& t, const char* key, double& out) {
  const std::string* v = t.find(key);
  if (!v) return false;
  char* end = nullptr;
  out = std::strtod(v->c_str(), &end);
  return end != v->c_str() && std::isfinite(out);
}

// Footprint rings (lon/lat) and ground elevation of one object; false if it has none.
bool footprint_of(const CityObject& o, SourceBuilding& b, double& ground, double& top) {
  std::vector<const CitySurface*> base;
  for (const auto& s : o.surfaces)
    if (s.kind == Surface::ground) base.push_back(&s);
  double zmin = 1e300;
  top = -1e300;
  for (const auto& s : o.surfaces)
    for (const auto& r : s.rings)
      for (const auto& v : r) zmin = std::min(zmin, v.z), top = std::max(top, v.z);
  if (base.empty()) {
    // no GroundSurface: the faces lying at the lowest z (a solid's bottom)
    for (const auto& s : o.surfaces) {
      bool low = !s.rings.empty() && s.rings[0].size() >= 3;
      for (const auto& r : s.rings)
        for (const auto& v : r) low = low && v.z <= zmin + 0.1;
      if (low) base.push_back(&s);
    }
  }
  double sum = 0;
  long n = 0;
  for (const CitySurface* s : base) {
    for (std::size_t k = 0; k < s->rings.size(); ++k) {
      LonLatRing r;
      for (const auto& v : s->rings[k]) r.push_back({v.lon, v.lat}), sum += v.z, ++n;
      // CityJSON rings never repeat their first vertex (spec § "Geometry
      // objects"); close them as OSM/GeoJSON rings are, so repair does not
      // report every CityJSON footprint as `unclosed_ring`
      if (!r.empty()) r.push_back(r.front());
      (k == 0 ? b.outers : b.inners).push_back(std::move(r));
    }
  }
  if (n > 0) ground = sum / n;
  return !b.outers.empty();
}

}  // namespace

Result<SourceData> read_cityjson(const std::string& path) {
  auto model = read_cityjson_model(path);
  if (!model.ok()) return Result<SourceData>::failure(model.errors.front());
  SourceData out;
  out.inputs.push_back(path);
  std::map<std::string, std::size_t> index;  // object id → position in out.buildings
  std::map<std::string, double> heights;     // id → height, for outlines made of parts
  std::vector<const CityObject*> outlines;   // Buildings without geometry, resolved after their parts
  for (const CityObject& o : model.value->objects) {
    if (o.type != "Building" && o.type != "BuildingPart") continue;
    SourceBuilding b;
    b.source_id = o.id;
    b.is_part = o.type == "BuildingPart";
    b.tags = o.attributes;
    b.tags.items.emplace_back(b.is_part ? "building:part" : "building", "yes");
    double ground = 0, top = 0;
    if (o.surfaces.empty() || !footprint_of(o, b, ground, top)) {
      if (!o.surfaces.empty()) {
        out.incomplete.push_back({o.id, "CityJSON: no GroundSurface and no face at the lowest z"});
      } else if (!o.children.empty()) {
        outlines.push_back(&o);
      } else {
        out.incomplete.push_back({o.id, "CityJSON: no Solid or MultiSurface geometry at LoD ≤ 2"});
      }
      continue;
    }
    Tags& t = b.tags;
    if (const std::string* rt = o.attributes.find("roofType")) {
      const std::string shape = roof_shape_of(*rt);
      if (!shape.empty()) t.items.emplace_back("roof:shape", shape);
    }
    double ridge = 0, eaves = 0, abs_ridge = 0, abs_eaves = 0, v = 0;
    const bool rel = number(t, "RelativeRidgeHeight", ridge), rel_e = number(t, "RelativeEavesHeight", eaves);
    const bool abs = number(t, "AbsoluteRidgeHeight", abs_ridge), abs_e = number(t, "AbsoluteEavesHeight", abs_eaves);
    double height = rel ? ridge : abs ? abs_ridge - ground : number(t, "measuredHeight", v) ? v : top - ground;
    t.items.emplace_back("height", fmt(height));
    if (rel && rel_e && ridge - eaves > 0) t.items.emplace_back("roof:height", fmt(ridge - eaves));
    else if (!rel && abs && abs_e && abs_ridge - abs_eaves > 0) t.items.emplace_back("roof:height", fmt(abs_ridge - abs_eaves));
    if (number(t, "storeysAboveGround", v)) t.items.emplace_back("building:levels", fmt(v));
    t.items.emplace_back("ele", fmt(ground));
    heights[o.id] = height;
    index[o.id] = out.buildings.size();
    out.buildings.push_back(std::move(b));
  }
  // a Building made only of BuildingParts: its outline is its parts' footprints
  for (const CityObject* o : outlines) {
    SourceBuilding b;
    b.source_id = o->id;
    b.tags = o->attributes;
    b.tags.items.emplace_back("building", "yes");
    double h = 0;
    for (const auto& c : o->children) {
      auto it = index.find(c);
      if (it == index.end()) continue;
      const SourceBuilding& part = out.buildings[it->second];
      b.outers.insert(b.outers.end(), part.outers.begin(), part.outers.end());
      b.inners.insert(b.inners.end(), part.inners.begin(), part.inners.end());
      h = std::max(h, heights[c]);
    }
    if (b.outers.empty()) {
      out.incomplete.push_back({o->id, "CityJSON: no geometry and none of its BuildingParts has a footprint"});
      continue;
    }
    b.tags.items.emplace_back("height", fmt(h));
    out.buildings.push_back(std::move(b));
  }
  return Result<SourceData>::success(std::move(out));
}

}  // namespace merian
