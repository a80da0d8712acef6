// CityJSON 1.1 / 2.0 (https://www.cityjson.org/specs/2.0.1/) as plain data:
// the city objects with their boundary surfaces, vertices already
// dequantised (`transform`) and reprojected to WGS84 lon/lat; z stays in the
// file's vertical datum (e.g. NAP for EPSG:7415). read_cityjson (pipeline.h)
// turns these into SourceBuildings; the roof benchmark and the landmarks
// read the surfaces themselves.
#pragma once
#include <string>
#include <vector>

#include "merian/model.h"
#include "merian/result.h"

namespace merian {

struct LonLatZ {
  double lon = 0, lat = 0, z = 0;
};

// One boundary surface: outer ring then holes (CityJSON rings are not
// closed: the first vertex is not repeated).
struct CitySurface {
  Surface kind = Surface::wall;  // RoofSurface → roof, GroundSurface → ground, anything else → wall
  std::vector<std::vector<LonLatZ>> rings;
};

struct CityObject {
  std::string id;
  std::string type;  // "Building", "BuildingPart", ...
  std::vector<std::string> parents, children;
  Tags attributes;   // every attribute, numbers and strings as text
  std::string lod;   // of the geometry taken ("" if none)
  std::vector<CitySurface> surfaces;  // exterior shells of that geometry
  bool has_semantics = false;         // surfaces carry their CityJSON semantic types
};

struct CityModel {
  std::string version;  // "1.1", "2.0"
  int epsg = 0;         // horizontal CRS used for the reprojection
  std::vector<CityObject> objects;  // file order
};

// True if `path` looks like CityJSON: ends in .city.json, or its first bytes
// hold "type": "CityJSON".
bool is_cityjson(const std::string& path);

// Parses the file and reprojects. `max_lod` picks, per object, the geometry
// with the highest LoD not above it (LoD2 for buildings, LoD3 for landmarks).
// Errors (value empty) name the file, the object and the reason: not JSON,
// not CityJSON, unsupported version, no transform, no or unknown CRS, a
// vertex index out of range.
Result<CityModel> read_cityjson_model(const std::string& path, double max_lod = 2.2);

}  // namespace merian
