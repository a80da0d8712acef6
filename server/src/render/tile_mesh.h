// A tile's .glb decoded into MeshData, for the thumbnail renderer and the tests
// that draw real tiles.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "merian/result.h"
#include "pass_runner.h"

namespace merian::render {

// A tile decoded once: its drawn primitives merged into one mesh (tile frame,
// glTF y up) and its MERIAN_shadow_volume primitive (docs/tile-format.md; empty
// when the tile has none).
struct TileMeshes {
  MeshData mesh, shadow;
};
Result<TileMeshes> load_tile_meshes(const std::string& path);

// Roof colours (docs/rendering.md "Roof colours"; client/src/core/roof_colours.js):
// appends 4 bytes for each of `vertices` — the feature's roof_colour ("#rrggbb", from the
// property table array `roof_colour`) with alpha 255 where the surface tag is roof
// (2), else zeros.
void append_roof_colours(size_t vertices, const std::vector<uint8_t>& surfaces, const std::vector<uint32_t>& feature_ids,
                         const nlohmann::json& roof_colour, std::vector<uint8_t>& out);

}  // namespace merian::render
