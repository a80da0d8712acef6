// A tile's .glb decoded into MeshData, for the thumbnail renderer and the tests
// that draw real tiles.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "feature_style.h"
#include "merian/result.h"
#include "pass_runner.h"

namespace merian::render {

// A tile decoded once: its drawn primitives merged into one mesh (tile frame,
// glTF y up) and its MERIAN_shadow_volume primitive (docs/tile-format.md; empty
// when the tile has none).
struct TileMeshes {
  MeshData mesh, shadow;
};
// With a feature style, the mesh carries its style attributes (feature_attributes.h);
// evaluation failures are the result's warnings (the features keep the defaults).
Result<TileMeshes> load_tile_meshes(const std::string& path, const style::FeatureStyle* features = nullptr);

}  // namespace merian::render
