// The guard before a run replaces its output: a nightly job whose input was
// cut short (a PBF has no footer, so a truncated extract reads as a smaller
// city) must not swap a good tileset for an empty or shrunken one.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "merian/result.h"

namespace merian {

// The share of the previous output's buildings a run must reach to replace
// it without --allow-shrink.
inline constexpr double kMinKeptShare = 0.9;
// How many buildings without geometry a refusal names.
inline constexpr std::size_t kNamedWithoutGeometry = 3;

// What the guard compares: buildings that have triangles, not rows (a run
// whose rows all parse but whose outlines all fail is as empty as no input).
struct ReplacementCounts {
  std::size_t with_geometry = 0;  // report.json counts.buildings_with_geometry
  std::size_t buildings_out = 0;  // rows; compared when the previous report predates buildings_with_geometry
  // "ID (reason)" of input buildings without geometry (refused at reading,
  // or no outline left after repair), by id; the first few are named
  std::vector<std::string> without_geometry;
};

// Fails, naming both counts and the first buildings without geometry, when
// `target` holds a previous output (its report.json) and the new result has
// no building with geometry, or fewer than kMinKeptShare of the previous
// count; `allow` lifts both. A target without a previous output (missing,
// empty, no readable report.json with counts) takes any result.
Result<bool> check_replacement(const std::string& target, const ReplacementCounts& n, bool allow);

}  // namespace merian
