#include "output_guard.h"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

namespace merian {

namespace {

// counts.buildings_out of the output in `target`, or -1 when there is none.
long previous_buildings_out(const std::string& target) {
  std::ifstream in(std::filesystem::path(target) / "report.json");
  if (!in) return -1;
  const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return -1;
  const auto c = j.find("counts");
  if (c == j.end() || !c->is_object()) return -1;
  const auto n = c->find("buildings_out");
  if (n == c->end() || !n->is_number_unsigned()) return -1;
  return n->get<long>();
}

}  // namespace

Result<bool> check_replacement(const std::string& target, std::size_t buildings_out, bool allow) {
  const long prev = previous_buildings_out(target);
  // an empty result over an empty output loses nothing (a --shard share without buildings, run again)
  if (allow || prev < 0 || (prev == 0 && buildings_out == 0)) return Result<bool>::success(true);
  const std::string counts = std::to_string(buildings_out) + " buildings, the previous output has " + std::to_string(prev);
  if (buildings_out == 0)
    return Result<bool>::failure(target + ": refusing to replace it with an empty result (" + counts +
                                 "); --allow-shrink replaces it anyway");
  if (static_cast<double>(buildings_out) < kMinKeptShare * static_cast<double>(prev))
    return Result<bool>::failure(target + ": refusing to replace it with a result below 90 % of it (" + counts +
                                 "); --allow-shrink replaces it anyway");
  return Result<bool>::success(true);
}

}  // namespace merian
