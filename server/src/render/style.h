// Validation of NPR styles (config/styles/*.json) against the one style schema,
// client/src/style/style.schema.json (compiled in), with valijson;
// client/src/gl/style.js checks the same schema (both run
// tests/server/render_style_cases.json).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace merian::render {

// The broken rule as {"style.<path>: <reason>"}; empty when valid.
std::vector<std::string> validate_style(const nlohmann::json& style);

// The schema itself (for tools and tests).
const nlohmann::json& style_schema();

}  // namespace merian::render
