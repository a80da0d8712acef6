// Façade parameters of the tile's walls (docs/tile-format.md "Façades"), for the
// procedural NPR façades of Döllner & Buchholz, "Non-Photorealism in 3D Geovirtual
// Environments", §6.5: windows on estimated floors, bays, doors, a material and an
// irregular blend, drawn by shaders/gbuffer.frag with an explicit level of detail.
//
// Like the shadow volumes and edge records nothing of it is stored but what the
// decoded mesh cannot tell (the property table's `levels`): wall length and the
// along-wall coordinate come from each wall face's vertices, floor height from the
// building's wall height and levels. Readers derive it from the decoded primitive
// (tile_reader.cpp with this function; client/src/core/facades.js is its twin,
// tests/data/facades/window_cases.json the cases both run).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace merian {

// The documented rule constants (docs/tile-format.md "Façades").
struct FacadeRule {
  double storey = 3.0;     // m per floor when building:levels is unknown (BuildingOptions::level_height)
  double bay = 3.0;        // m: the target width of one bay (one window column)
  double min_bay = 2.0;    // m: a wall shorter than this has no window column
  double min_height = 2.0; // m: a wall lower than this has no floor
};

// Floors of a building whose walls reach `wall_height` m above its base: its
// building:levels when known (> 0), else the wall height at one storey each
// (at least 1); 0 below min_height.
int facade_floors(int levels, double wall_height, const FacadeRule& rule = {});
// Bays (window columns) of a wall `length` m long: round(length / bay), at least 1
// from min_bay on, 0 below it.
int facade_bays(double length, const FacadeRule& rule = {});

// A decoded primitive's triangles (glTF y up) and its rows.
struct FacadeInput {
  const std::vector<float>* positions = nullptr;
  const std::vector<float>* normals = nullptr;
  const std::vector<uint32_t>* feature_ids = nullptr;
  const std::vector<uint8_t>* surfaces = nullptr;  // empty: walls are the vertical triangles
  const std::vector<uint32_t>* indices = nullptr;
  std::vector<int> levels;               // per feature, -1 unknown
  std::vector<std::string> source_ids;   // per feature: the noise seed
  // per feature: its doors (entrance=* nodes on the outline) as x, z pairs in the
  // tile frame (glTF y up); empty when the tile has none
  std::vector<std::vector<float>> doors;
};

struct FacadeWall {
  uint32_t feature = 0;
  float length = 0;  // m
  int floors = 0, bays = 0;
  float floor_height = 0;
  bool door = false;  // the door takes the ground-floor window of its bay
  int windows() const { return floors * bays - (door && floors > 0 && bays > 0 ? 1 : 0); }
};

struct Facades {
  // 8 floats per vertex, zeros off walls: (u along the wall from its start, m;
  // height above the building's base, m; bay width, m; floor height, m) then
  // (floors; door position along the wall, m, -1 none; wall length, m; seed in [0, 1)).
  std::vector<float> vertex;
  // 7 floats per feature: its box (min xyz, max xyz, tile frame, glTF y up) and its
  // floor height (0: no façade) — what the level of detail needs per building.
  std::vector<float> features;
  std::vector<FacadeWall> walls;  // in order of their first triangle
};

Facades derive_facades(const FacadeInput& in, const FacadeRule& rule = {});

// The property table's `entrances` of one row as the metadata readers give it (an
// array of [x, z] INT16 decimetres, docs/tile-format.md "Façades") as x, z in metres
// (the float of d / 10); an element that is not two integers within ±32767 is left
// out, a row that is not an array has none. entranceMetres (client/src/core/facades.js)
// is the twin; shared cases tests/data/facades/entrance_cases.json.
std::vector<float> entrance_metres(const nlohmann::json& row);

// The per-building seed (tiler/src/derive/edge_records.cpp): FNV-1a 32 over the source
// id, mixed with k (murmur3 fmix); the edge seeds (k the edge's index within the
// building) and the façade noise (k 0) both draw from it.
uint32_t seed_of(const std::string& source_id, uint32_t k);

}  // namespace merian
