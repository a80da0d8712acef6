// A tile's .glb decoded into MeshData, for the thumbnail renderer and the tests
// that draw real tiles.
#pragma once
#include <string>

#include "merian/result.h"
#include "pass_runner.h"

namespace merian::render {

// The tile's drawn primitives merged into one mesh (tile frame, glTF y up), or
// with `shadow` its MERIAN_shadow_volume primitive (docs/tile-format.md).
Result<MeshData> load_tile_mesh(const std::string& path, bool shadow = false);

}  // namespace merian::render
