// What a feature style gives a tile's vertices (docs/styling.md "In the passes"), one
// evaluation per feature from the property table: location 3 the style colour (RGBA8:
// roofColor on roof vertices where set, else color; alpha the weight over the palette;
// unset zeros), location 4 the style flags (RGBA8: x shown 255 / hidden 0).
// client/src/style/feature_attributes.js computes the same bytes for the browser.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "feature_style.h"

namespace merian::render {

struct FeatureAttributes {
  std::vector<uint8_t> colours, flags;  // 4 bytes per vertex each
  std::vector<std::string> errors;      // the first evaluation failure ("feature N: …"), if any
};

// properties: the property table's {name: [value per feature]} (TileContent::properties
// ["properties"]); surfaces may be empty (no tags: nothing is roof).
FeatureAttributes feature_attributes(size_t vertices, const std::vector<uint8_t>& surfaces,
                                     const std::vector<uint32_t>& feature_ids, const nlohmann::json& properties,
                                     const style::FeatureStyle& style);

}  // namespace merian::render
