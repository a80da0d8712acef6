// Validation of NPR styles (config/styles/*.json) against the rules in
// config/styles/README.md; client/src/gl/style.js checks the same rules.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace merian::render {

// Every rule the style breaks, as "style.<path>: <reason>"; empty when valid.
std::vector<std::string> validate_style(const nlohmann::json& style);

}  // namespace merian::render
