// The height a generalized prism stands at for one building (docs/tile-format.md
// "Levels"): its mean height over the footprint, the roof counting half (a gabled
// roof's volume is half its box).
#pragma once
#include <algorithm>

#include "merian/model.h"

namespace merian {

inline double mean_height(const Building& b) { return std::max(0.0, b.height - 0.5 * std::min(b.roof.height, b.height)); }

}  // namespace merian
