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
  std::vector<uint32_t> indices;      // triangles
  std::vector<uint32_t> outline;      // CESIUM_primitive_outline line pairs, into the decoded vertices
};

struct DecodedTile {
  std::vector<DecodedPrimitive> primitives;
  // The property table as plain JSON: {"class": "...", "count": N,
  // "properties": {"name": [v0, v1, ...], ...}} — one array entry per feature.
  nlohmann::json properties;
  nlohmann::json gltf;  // the glTF JSON chunk, as written
};

Result<DecodedTile> read_glb_bytes(const std::vector<uint8_t>& bytes);
Result<DecodedTile> read_glb_file(const std::string& path);

}  // namespace merian
