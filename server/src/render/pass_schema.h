// passes.json against shaders/passes.schema.json (JSON Schema draft 7), checked
// with valijson; the browser runner checks the same schema with
// client/src/core/json_schema.js. Kept in its own TU: valijson is header-only and
// heavy to compile.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace merian::render {

// The deepest failure as "<JSON pointer>: <reason>" ("" pointer: the document
// itself), or nullopt when doc conforms. A schema that is not a schema is a failure
// too, named as such.
std::optional<std::string> schema_failure(const nlohmann::json& schema, const nlohmann::json& doc);

}  // namespace merian::render
