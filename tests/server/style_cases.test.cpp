// 3D Tiles Styling in the OSMesa runner (server/src/render/style_expr*.cpp,
// feature_style.cpp) against the case file both runners read (tests/data/style/cases.json;
// tests/client/style_cases.test.mjs runs the same cases through client/src/style).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "feature_style.h"
#include "style_expr.h"

namespace merian::style {
namespace {

using nlohmann::json;

json load_cases() {
  std::ifstream in(std::string(MERIAN_SOURCE_DIR) + "/tests/data/style/cases.json");
  return json::parse(in);
}

// Equal JSON with numbers within 1e-12 relative (libm differs in the last bits).
bool close(const json& a, const json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return x == y || std::fabs(x - y) <= 1e-12 * std::max({1.0, std::fabs(x), std::fabs(y)});
  }
  if (a.is_array()) {
    if (!b.is_array() || a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (!close(a[i], b[i])) return false;
    return true;
  }
  if (a.is_object()) {
    if (!b.is_object() || a.size() != b.size()) return false;
    for (const auto& [k, v] : a.items())
      if (!b.contains(k) || !close(v, b[k])) return false;
    return true;
  }
  return a == b;
}

TEST(StyleCases, ExpressionsGiveTheirValueOrError) {
  const json cases = load_cases();
  const json& feature = cases["feature"];
  ASSERT_GT(cases["expressions"].size(), 200u);
  for (const json& c : cases["expressions"]) {
    const std::string text = c["expression"].get<std::string>();
    SCOPED_TRACE(text);
    const ParseResult r = parse_expression(text);
    if (c.contains("syntax")) {
      ASSERT_FALSE(r.ast);
      EXPECT_EQ(r.col, c["syntax"]["col"].get<int>());
      EXPECT_EQ(r.reason, c["syntax"]["reason"].get<std::string>());
      continue;
    }
    ASSERT_TRUE(r.ast) << "col " << r.col << ": " << r.reason;
    const EvalResult v = evaluate(*r.ast, [&](const std::string& n) {
      return feature.contains(n) ? from_property(feature[n]) : Value::undefined();
    });
    if (c.contains("error")) {
      EXPECT_EQ(v.error, c["error"].get<std::string>());
    } else {
      ASSERT_EQ(v.error, "");
      EXPECT_TRUE(close(encode_value(v.value), c["value"])) << encode_value(v.value).dump() << " vs " << c["value"].dump();
    }
  }
}

json encode_all(const FeatureValues& r) {
  json out = json::object();
  for (const auto& [k, v] : r.values) out[k] = encode_value(v);
  if (!r.meta.empty()) {
    out["meta"] = json::object();
    for (const auto& [k, v] : r.meta) out["meta"][k] = encode_value(v);
  }
  return out;
}

PropertyFn properties_of(const json& p) {
  return [&p](const std::string& n) -> const json* { return p.contains(n) ? &p[n] : nullptr; };
}

TEST(StyleCases, FeatureStylesGiveTheSameValuesPerFeature) {
  const json cases = load_cases();
  for (const json& s : cases["styles"]) {
    SCOPED_TRACE(s["name"].get<std::string>());
    const CompileResult c = compile_feature_style(s["features"], s["name"].get<std::string>());
    ASSERT_TRUE(c.errors.empty()) << c.errors[0];
    for (const json& f : s["cases"]) {
      const FeatureValues r = evaluate_feature(c.style, properties_of(f["properties"]));
      ASSERT_EQ(r.error, "");
      EXPECT_TRUE(close(encode_all(r), f["result"])) << f["properties"].dump() << ": " << encode_all(r).dump();
    }
  }
}

TEST(StyleCases, MalformedStylesNameTheStylePropertyAndColumn) {
  const json cases = load_cases();
  for (const json& s : cases["malformed"]) {
    const CompileResult c = compile_feature_style(s["features"], s["name"].get<std::string>());
    EXPECT_EQ(json(c.errors), s["errors"]) << s["name"];
  }
}

TEST(StyleCases, EvaluationFailuresNameTheStyleAndProperty) {
  const json cases = load_cases();
  for (const json& s : cases["runtime"]) {
    const CompileResult c = compile_feature_style(s["features"], s["name"].get<std::string>());
    ASSERT_TRUE(c.errors.empty());
    EXPECT_EQ(evaluate_feature(c.style, properties_of(s["properties"])).error, s["error"].get<std::string>());
  }
}

}  // namespace
}  // namespace merian::style
