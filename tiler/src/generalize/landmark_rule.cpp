// The landmark rule (config/landmarks.json, docs/tile-format.md "Landmark
// tier"): which OSM buildings stay recognisable at every level. Landmarks
// are what orientation in a city map leans on (Lynch's "landmarks"; Glander
// & Döllner keep them out of the cell aggregation), so they are never merged
// into a block and never left out of a view by screen-space error.
#include <cmath>

#include "merian/pipeline.h"
#include "../io/config_json.h"
#include "../model/geometry2d.h"

namespace merian {

Result<LandmarkRule> parse_landmark_rule(const std::string& text) {
  using R = Result<LandmarkRule>;
  auto parsed = parse_config_object(text, "landmark rule");
  if (!parsed.ok()) return R::failure(parsed.errors.front());
  nlohmann::json j = std::move(*parsed.value);
  LandmarkRule rule;
  for (const auto& [k, v] : j.items()) {
    if (k == "about") continue;
    if (k == "min_height") {
      if (!v.is_number() || !(v.get<double>() > 0)) return R::failure("landmark rule: min_height must be a positive number");
      rule.min_height = v.get<double>();
    } else if (k == "any_of") {
      if (!v.is_array()) return R::failure("landmark rule: any_of must be an array");
      for (std::size_t i = 0; i < v.size(); ++i) {
        const auto& m = v[i];
        const std::string where = "landmark rule: any_of[" + std::to_string(i) + "]";
        if (!m.is_object() || !m.contains("key") || !m["key"].is_string() || m["key"].get<std::string>().empty())
          return R::failure(where + " needs a non-empty string \"key\"");
        LandmarkRule::Match match{m["key"].get<std::string>(), {}};
        if (m.contains("values")) {
          if (!m["values"].is_array()) return R::failure(where + ".values must be an array of strings");
          for (const auto& s : m["values"]) {
            if (!s.is_string()) return R::failure(where + ".values must be an array of strings");
            match.values.push_back(s.get<std::string>());
          }
        }
        for (const auto& [mk, mv] : m.items())
          if (mk != "key" && mk != "values") return R::failure(where + ": unknown member \"" + mk + "\"");
        rule.any_of.push_back(std::move(match));
      }
    } else {
      return R::failure("landmark rule: unknown member \"" + k + "\"");
    }
  }
  return R::success(std::move(rule));
}

std::string landmark_reason(const Tags& tags, double height, const LandmarkRule& rule) {
  for (const auto& m : rule.any_of) {
    const std::string* v = tags.find(m.key);
    if (!v || v->empty() || *v == "no") continue;
    if (m.values.empty()) return "tag:" + m.key;
    for (const auto& want : m.values)
      if (*v == want) return "tag:" + m.key;
  }
  if (height >= rule.min_height) return "height";
  return "";
}

long mark_landmark_parts(std::vector<Building>& bs) {
  // landmark outlines are few: test each part against their boxes
  struct Outline {
    uint32_t i;
    double x0, y0, x1, y1;
  };
  std::vector<Outline> outlines;
  for (uint32_t i = 0; i < bs.size(); ++i) {
    if (bs[i].is_part || bs[i].landmark_tier.empty()) continue;
    Outline o{i, 1e300, 1e300, -1e300, -1e300};
    for (const auto& p : bs[i].footprint)
      for (const auto& v : p.outer) o.x0 = std::min(o.x0, v.x), o.y0 = std::min(o.y0, v.y), o.x1 = std::max(o.x1, v.x), o.y1 = std::max(o.y1, v.y);
    if (o.x0 <= o.x1) outlines.push_back(o);
  }
  long joined = 0;
  for (auto& part : bs) {
    if (!part.is_part || !part.landmark_tier.empty() || part.footprint.empty()) continue;
    const Vec2 c = part.centroid;
    for (const auto& o : outlines) {
      if (c.x < o.x0 || c.x > o.x1 || c.y < o.y0 || c.y > o.y1) continue;
      bool in = false;
      for (const auto& p : bs[o.i].footprint) in = in || geo2::inside(p.outer, c);
      if (!in) continue;
      part.landmark_tier = "part_of_landmark";
      ++joined;
      break;
    }
  }
  return joined;
}

}  // namespace merian
