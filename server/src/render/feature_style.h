// A style's `features` block: a 3D Tiles style (spec "Styling": defines, show, color,
// meta; conditions) plus merian's NPR properties (config/styles/README.md "Feature
// styles"), compiled once and evaluated per feature. client/src/style/feature_style.js
// is the same; both are held to tests/data/style/cases.json.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "style_expr.h"

namespace merian::style {

struct Compiled {            // one property: a single expression or conditions
  NodePtr expr;                                   // when not conditions
  std::vector<std::pair<NodePtr, NodePtr>> conditions;
  bool has_conditions = false;
};

struct FeatureStyle {
  std::string name;                        // the style's name, for errors
  std::map<std::string, NodePtr> defines;
  std::vector<std::pair<std::string, Compiled>> props;  // in the order of the style
  std::vector<std::pair<std::string, NodePtr>> meta;
};

struct CompileResult {
  FeatureStyle style;
  std::vector<std::string> errors;  // 'style "<name>": features.<path>: …'
};
CompileResult compile_feature_style(const nlohmann::json& features, const std::string& name);

// The value type each feature property must have ("boolean", "vec4", "number").
const std::map<std::string, std::string>& feature_properties();

struct FeatureValues {
  std::map<std::string, Value> values;  // the properties the style sets (undefined: no condition held)
  std::map<std::string, Value> meta;
  std::string error;                    // names the style, property and reason; empty on success
};
// property(name) → the feature's raw property-table value (JSON; null when absent → undefined).
using PropertyFn = std::function<const nlohmann::json*(const std::string&)>;
FeatureValues evaluate_feature(const FeatureStyle& style, const PropertyFn& property);

}  // namespace merian::style
