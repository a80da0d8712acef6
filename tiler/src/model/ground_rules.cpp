// The ground rules (config/ground.json, docs/tile-format.md "Ground features"): which
// OSM ways and areas are drawn as which ground class, how wide a line is
// drawn, and which class wins where areas overlap (water inside a park cuts
// the park; a street over a river is a bridge and cuts the water).
#include <algorithm>
#include <cstring>
#include <iterator>

#include "merian/pipeline.h"
#include "../io/config_json.h"

namespace merian {
namespace {

constexpr const char* kClassNames[] = {"street", "rail", "pedestrian", "water", "green", "wood"};
constexpr int kFirstGround = static_cast<int>(Surface::street);

bool class_of(const nlohmann::json& v, Surface& out) {
  if (!v.is_string()) return false;
  for (int i = 0; i < kSurfaceCount - kFirstGround; ++i)
    if (v.get<std::string>() == kClassNames[i]) {
      out = static_cast<Surface>(kFirstGround + i);
      return true;
    }
  return false;
}

bool key_value(const nlohmann::json& m, std::string& key, std::string& value) {
  if (!m.is_object() || !m.contains("key") || !m["key"].is_string() || !m.contains("value") || !m["value"].is_string())
    return false;
  key = m["key"].get<std::string>();
  value = m["value"].get<std::string>();
  return !key.empty() && !value.empty();
}

}  // namespace

const char* ground_class_name(Surface s) {
  const int i = static_cast<int>(s) - kFirstGround;
  return i >= 0 && i < kSurfaceCount - kFirstGround ? kClassNames[i] : "";
}

Result<GroundRules> parse_ground_rules(const std::string& text) {
  using R = Result<GroundRules>;
  auto parsed = parse_config_object(text, "ground rules");
  if (!parsed.ok()) return R::failure(parsed.errors.front());
  nlohmann::json j = std::move(*parsed.value);
  GroundRules rules;
  // the classes are the surface ids 3.. of the tile contract, in this order
  if (!j.contains("classes") || !j["classes"].is_array() || j["classes"].size() != std::size(kClassNames))
    return R::failure("ground rules: classes must list the " + std::to_string(std::size(kClassNames)) + " ground classes");
  for (std::size_t i = 0; i < std::size(kClassNames); ++i)
    if (j["classes"][i] != kClassNames[i])
      return R::failure("ground rules: classes[" + std::to_string(i) + "] must be \"" + kClassNames[i] + "\" (surface id " +
                        std::to_string(kFirstGround + i) + ")");
  if (!j.contains("priority") || !j["priority"].is_array()) return R::failure("ground rules: priority must be an array of classes");
  for (std::size_t i = 0; i < j["priority"].size(); ++i) {
    Surface c;
    if (!class_of(j["priority"][i], c)) return R::failure("ground rules: priority[" + std::to_string(i) + "] is not a ground class");
    if (std::find(rules.priority.begin(), rules.priority.end(), c) != rules.priority.end())
      return R::failure("ground rules: priority[" + std::to_string(i) + "] repeats a class");
    rules.priority.push_back(c);
  }
  if (rules.priority.size() != std::size(kClassNames)) return R::failure("ground rules: priority must rank every class once");
  for (const char* list : {"lines", "areas"}) {
    if (!j.contains(list) || !j[list].is_array()) return R::failure(std::string("ground rules: ") + list + " must be an array");
    for (std::size_t i = 0; i < j[list].size(); ++i) {
      const auto& m = j[list][i];
      const std::string where = std::string("ground rules: ") + list + "[" + std::to_string(i) + "]";
      std::string key, value;
      Surface c;
      if (!key_value(m, key, value)) return R::failure(where + " needs non-empty string \"key\" and \"value\"");
      if (!m.contains("class") || !class_of(m["class"], c)) return R::failure(where + ".class is not a ground class");
      if (std::strcmp(list, "lines") == 0) {
        if (!m.contains("width") || !m["width"].is_number() || !(m["width"].get<double>() > 0))
          return R::failure(where + ".width must be a positive number of metres");
        rules.lines.push_back({key, value, c, m["width"].get<double>()});
      } else {
        rules.areas.push_back({key, value, c});
      }
    }
  }
  if (j.contains("coastline")) {
    if (!j["coastline"].is_object() || !j["coastline"].contains("class") || !class_of(j["coastline"]["class"], rules.coastline))
      return R::failure("ground rules: coastline.class is not a ground class");
  }
  return R::success(std::move(rules));
}

const GroundRules::LineRule* ground_line_rule(const GroundRules& rules, const std::string& kind) {
  const auto eq = kind.find('=');
  if (eq == std::string::npos) return nullptr;
  for (const auto& r : rules.lines)
    if (kind.compare(0, eq, r.key) == 0 && eq == r.key.size() && kind.compare(eq + 1, std::string::npos, r.value) == 0) return &r;
  return nullptr;
}

}  // namespace merian
