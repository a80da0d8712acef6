#include "output_guard.h"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

namespace merian {

namespace {

// counts.<key> of the output in `target`, or -1 when there is none.
long previous_count(const std::string& target, const char* key) {
  std::ifstream in(std::filesystem::path(target) / "report.json");
  if (!in) return -1;
  const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return -1;
  const auto c = j.find("counts");
  if (c == j.end() || !c->is_object()) return -1;
  const auto n = c->find(key);
  if (n == c->end() || !n->is_number_unsigned()) return -1;
  return n->get<long>();
}

// "; without geometry: a (why), b (why), c (why) and 4 more", or "".
std::string named(const std::vector<std::string>& without) {
  if (without.empty()) return "";
  std::string s = "; without geometry: ";
  for (std::size_t i = 0; i < without.size() && i < kNamedWithoutGeometry; ++i) s += (i ? ", " : "") + without[i];
  if (without.size() > kNamedWithoutGeometry) s += " and " + std::to_string(without.size() - kNamedWithoutGeometry) + " more";
  return s;
}

}  // namespace

Result<bool> check_replacement(const std::string& target, const ReplacementCounts& n, bool allow) {
  long prev = previous_count(target, "buildings_with_geometry");
  std::size_t now = n.with_geometry;
  const char* what = " buildings with geometry, the previous output has ";
  if (prev < 0 && (prev = previous_count(target, "buildings_out")) >= 0) now = n.buildings_out, what = " buildings, the previous output has ";
  // an empty result over an empty output loses nothing (a --shard share without buildings, run again)
  if (allow || prev < 0 || (prev == 0 && n.with_geometry == 0)) return Result<bool>::success(true);
  const std::string rest = std::to_string(prev) + named(n.without_geometry) + "); --allow-shrink replaces it anyway";
  if (n.with_geometry == 0)
    return Result<bool>::failure(target + ": refusing to replace it with an empty result (0 buildings with geometry, "
                                          "the previous output has " + rest);
  if (static_cast<double>(now) < kMinKeptShare * static_cast<double>(prev))
    return Result<bool>::failure(target + ": refusing to replace it with a result below 90 % of it (" +
                                 std::to_string(now) + what + rest);
  return Result<bool>::success(true);
}

}  // namespace merian
