// The guard before a run replaces its output: a nightly job whose input was
// cut short (a PBF has no footer, so a truncated extract reads as a smaller
// city) must not swap a good tileset for an empty or shrunken one.
#pragma once
#include <cstddef>
#include <string>

#include "merian/result.h"

namespace merian {

// The share of the previous output's buildings_out a run must reach to
// replace it without --allow-shrink.
inline constexpr double kMinKeptShare = 0.9;

// Fails, naming both counts, when `target` holds a previous output (its
// report.json) and the new result has no buildings, or fewer than
// kMinKeptShare of the previous buildings_out; `allow` lifts both. A target
// without a previous output (missing, empty, no readable report.json with
// counts.buildings_out) takes any result.
Result<bool> check_replacement(const std::string& target, std::size_t buildings_out, bool allow);

}  // namespace merian
