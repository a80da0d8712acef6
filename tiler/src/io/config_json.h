// The prologue the tiler's JSON configs share (config/landmarks.json,
// config/ground.json): the text must parse and its top level must be an object.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "merian/result.h"

namespace merian {

// The parsed object, or one error "WHAT: not JSON: …" / "WHAT: the top level
// must be an object", where WHAT names the config ("landmark rule").
Result<nlohmann::json> parse_config_object(const std::string& text, const std::string& what);

}  // namespace merian
