#include "feature_attributes.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace merian::render {
namespace {

uint8_t byte(double x) { return uint8_t(std::floor(std::min(1.0, std::max(0.0, x)) * 255 + 0.5)); }

}  // namespace

FeatureAttributes feature_attributes(size_t n, const std::vector<uint8_t>& surfaces,
                                     const std::vector<uint32_t>& feature_ids, const nlohmann::json& properties,
                                     const style::FeatureStyle& fs) {
  FeatureAttributes out;
  out.colours.assign(4 * n, 0);
  out.flags.assign(4 * n, 0);
  std::map<uint32_t, style::FeatureValues> per_feature;
  auto values_of = [&](uint32_t f) -> const style::FeatureValues& {
    auto it = per_feature.find(f);
    if (it != per_feature.end()) return it->second;
    style::FeatureValues v = style::evaluate_feature(fs, [&](const std::string& name) -> const nlohmann::json* {
      if (!properties.is_object() || !properties.contains(name)) return nullptr;
      const nlohmann::json& column = properties[name];
      return column.is_array() && f < column.size() ? &column[f] : nullptr;
    });
    if (!v.error.empty()) {
      if (out.errors.empty()) out.errors.push_back("feature " + std::to_string(f) + ": " + v.error);
      v = {};  // the feature keeps the defaults
    }
    return per_feature.emplace(f, std::move(v)).first->second;
  };
  auto set = [](const style::FeatureValues& v, const char* key) -> const style::Value* {
    auto it = v.values.find(key);
    return it != v.values.end() && it->second.kind == style::Value::Kind::Vec ? &it->second : nullptr;
  };
  for (size_t i = 0; i < n; ++i) {
    const style::FeatureValues& v = values_of(feature_ids.size() == n ? feature_ids[i] : 0);
    const bool roof = surfaces.size() == n && surfaces[i] == 2;
    const style::Value* c = roof ? set(v, "roofColor") : nullptr;
    if (!c) c = set(v, "color");
    if (c)
      for (size_t k = 0; k < 4; ++k) out.colours[4 * i + k] = byte(c->v[k]);
    auto show = v.values.find("show");
    const bool hidden = show != v.values.end() && show->second.kind == style::Value::Kind::Boolean && !show->second.b;
    out.flags[4 * i] = hidden ? 0 : 255;
  }
  return out;
}

}  // namespace merian::render
