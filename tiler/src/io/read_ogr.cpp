// GeoJSON (and any other OGR vector source) reader. Every feature of every
// layer is a building object: Polygon and MultiPolygon geometries become
// rings (transformed to WGS84 lon/lat if the layer has another CRS); features
// without a polygonal geometry are reported incomplete. Attributes become
// tags, so `height`, `building:levels`... mean the same as in OSM.
// A PostGIS table is such a source too: "PG:host=… dbname=… tables=T" (GDAL's
// PostgreSQL driver); its password never reaches messages or report.json.
#include <memory>

#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include "merian/cityjson.h"
#include "merian/pipeline.h"

namespace merian {
namespace {

LonLatRing ring_of(const OGRLinearRing* r) {
  LonLatRing out;
  if (!r) return out;
  const int n = r->getNumPoints();
  out.reserve(n);
  for (int i = 0; i < n; ++i) out.push_back({r->getX(i), r->getY(i)});
  // As given: closed rings repeat the first vertex; repair closes the others.
  return out;
}

void add_polygon(const OGRPolygon* p, SourceBuilding& b) {
  b.outers.push_back(ring_of(p->getExteriorRing()));
  for (int i = 0; i < p->getNumInteriorRings(); ++i) b.inners.push_back(ring_of(p->getInteriorRing(i)));
}

}  // namespace

std::string shown_source(const std::string& path) {
  std::string out = path;
  for (std::size_t at = out.find("password="); at != std::string::npos; at = out.find("password=", at + 1)) {
    const std::size_t v = at + 9;
    std::size_t end = v;
    if (end < out.size() && out[end] == '\'') {
      end = out.find('\'', end + 1);
      end = end == std::string::npos ? out.size() : end + 1;
    } else {
      while (end < out.size() && out[end] != ' ') ++end;
    }
    out.replace(v, end - v, "***");
  }
  return out;
}

namespace {

// GDAL's first error since the last reset (later ones follow from it: a
// missing PG table's "relation does not exist", then "cursor does not
// exist"), as one line of a message: its first line, trimmed, the password
// hidden (a PG: message may quote the connection string).
std::string& first_gdal_error() {
  thread_local std::string first;
  return first;
}
void CPL_STDCALL keep_first_error(CPLErr cls, CPLErrorNum, const char* msg) {
  if (cls >= CE_Failure && first_gdal_error().empty() && msg) first_gdal_error() = msg;
}
std::string gdal_reason() {
  std::string s = shown_source(first_gdal_error().empty() ? CPLGetLastErrorMsg() : first_gdal_error());
  s = s.substr(0, s.find('\n'));
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}
void reset_gdal_errors() {
  CPLErrorReset();
  first_gdal_error().clear();
}

}  // namespace

Result<SourceData> read_ogr(const std::string& source) {
  const std::string path = shown_source(source);
  GDALAllRegister();
  // GDAL's own warnings (e.g. "Non closed ring detected") are not errors of
  // the run: repair names what it fixed, per building, in the report.
  CPLPushErrorHandler(keep_first_error);
  struct Pop { ~Pop() { CPLPopErrorHandler(); } } pop;
  reset_gdal_errors();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(source.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!ds) {
    const std::string why = gdal_reason();  // e.g. that a GeoJSON ends early
    return Result<SourceData>::failure(path + ": cannot open as a vector data source" + (why.empty() ? "" : " (" + why + ")"));
  }
  if (ds->GetLayerCount() == 0)
    return Result<SourceData>::failure(path + ": no layers (for PG:, does the table in tables= exist?)");
  SourceData out;
  out.inputs.push_back(path);
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  for (OGRLayer* layer : ds->GetLayers()) {
    std::unique_ptr<OGRCoordinateTransformation> ct;
    if (const OGRSpatialReference* srs = layer->GetSpatialRef(); srs && !srs->IsSame(&wgs84))
      ct.reset(OGRCreateCoordinateTransformation(srs, &wgs84));
    const std::string lname = ds->GetLayerCount() > 1 ? std::string(layer->GetName()) + "/" : "";
    // a layer that fails while it is read (PG: a table in tables= that does
    // not exist reads as a layer without features) is an input error, not an
    // empty city
    reset_gdal_errors();
    for (auto& f : *layer) {
      SourceBuilding b;
      const int idf = f->GetFieldIndex("id");
      b.source_id = lname + (idf >= 0 && f->IsFieldSetAndNotNull(idf) ? f->GetFieldAsString(idf)
                                                                     : std::to_string(f->GetFID()));
      for (int i = 0; i < f->GetFieldCount(); ++i)
        if (f->IsFieldSetAndNotNull(i) && i != idf)
          b.tags.items.emplace_back(f->GetFieldDefnRef(i)->GetNameRef(), f->GetFieldAsString(i));
      if (!b.tags.find("building") && !b.tags.find("building:part")) b.tags.items.emplace_back("building", "yes");
      if (const auto* v = b.tags.find("building:part"); v && !b.tags.find("building")) b.is_part = true;
      OGRGeometry* g = f->GetGeometryRef();
      if (g && ct) g->transform(ct.get());
      const auto type = g ? wkbFlatten(g->getGeometryType()) : wkbNone;
      if (type == wkbPolygon) {
        add_polygon(g->toPolygon(), b);
      } else if (type == wkbMultiPolygon) {
        for (const auto* p : g->toMultiPolygon()) add_polygon(p, b);
      } else {
        out.incomplete.push_back({b.source_id, g ? "geometry is not a polygon" : "no geometry"});
        continue;
      }
      out.buildings.push_back(std::move(b));
    }
    if (CPLGetLastErrorType() >= CE_Failure)
      return Result<SourceData>::failure(path + ": layer '" + layer->GetName() + "' cannot be read: " + gdal_reason());
  }
  return Result<SourceData>::success(std::move(out));
}

Result<SourceData> read_input(const std::string& path) {
  auto ends = [&](const char* s) {
    const std::string e = s;
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  auto r = (ends(".pbf") || ends(".osm") || ends(".osm.bz2") || ends(".osm.gz")) ? read_osm(path)
           : is_cityjson(path)                                                   ? read_cityjson(path)
                                                                                 : read_ogr(path);
  if (r.ok()) refuse_invalid_coordinates(*r.value);
  return r;
}

}  // namespace merian
