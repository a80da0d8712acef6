// Decoding of merian .glb tiles (Draco included) into plain arrays. Used by
// `merian-tiler inspect`, the tests, and the server's OSMesa renderer, so that
// there is exactly one reader of the tile contract (docs/tile-format.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "merian/result.h"

namespace merian {

struct DecodedPrimitive {
  std::vector<float> positions;       // xyz per vertex, glTF frame (y up), metres, tile-local
  std::vector<float> normals;         // xyz per vertex, unit length
  std::vector<uint32_t> feature_ids;  // one per vertex (EXT_mesh_features, _FEATURE_ID_0)
  // One per vertex, 0 ground, 1 wall, 2 roof: the EXT_mesh_features set labelled "surface"
  // (_FEATURE_ID_1, docs/tile-format.md "Surface tags"); empty if the tile has none.
  std::vector<uint8_t> surfaces;
  std::vector<uint32_t> indices;      // triangles
  std::vector<uint32_t> outline;      // CESIUM_primitive_outline line pairs, into the decoded vertices
  // MERIAN_npr_edges (docs/tile-format.md), per edge: outline edges first, then smooth seams.
  std::vector<uint32_t> edge_lines;   // pairs into the decoded vertices
  std::vector<float> edge_normals;    // 6 per edge: face A (= the first vertex's normal), face B
  std::vector<uint16_t> edge_info;    // class (bits 0-2) | smooth (bit 3) | seed (bits 4-15)
  // Façade parameters (docs/tile-format.md "Façades", merian/facade.h), derived from
  // this primitive and the rows: 8 floats per vertex (zeros off walls) and 7 per
  // feature (its box, its floor height); empty without feature ids or normals.
  std::vector<float> facade;
  std::vector<float> facade_features;
};

struct DecodedTile {
  std::vector<DecodedPrimitive> primitives;  // what a viewer draws
  // The MERIAN_shadow_volume primitive (docs/tile-format.md), not in
  // `primitives`; empty if the tile has none. normals = each vertex's face normal.
  DecodedPrimitive shadow_volume;
  // The property table as plain JSON: {"class": "...", "count": N,
  // "properties": {"name": [v0, v1, ...], ...}} — one array entry per feature.
  nlohmann::json properties;
  nlohmann::json gltf;  // the glTF JSON chunk, as written
};

Result<DecodedTile> read_glb_bytes(const std::vector<uint8_t>& bytes);
Result<DecodedTile> read_glb_file(const std::string& path);

}  // namespace merian
