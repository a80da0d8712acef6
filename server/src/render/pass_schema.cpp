#include "pass_schema.h"

#include <exception>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

namespace merian::render {
namespace {

// valijson's context ["<root>", "[passes]", "[0]", "[uniforms]", "[u_x]"] → the JSON
// pointer "/passes/0/uniforms/u_x" (RFC 6901: '~' → "~0", '/' → "~1").
std::string pointer(const std::vector<std::string>& context) {
  std::string out;
  for (size_t i = 1; i < context.size(); ++i) {
    std::string part = context[i];
    if (part.size() >= 2 && part.front() == '[' && part.back() == ']') part = part.substr(1, part.size() - 2);
    if (part.size() >= 2 && part.front() == '"' && part.back() == '"') part = part.substr(1, part.size() - 2);
    out += '/';
    for (char c : part) out += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
  }
  return out;
}

}  // namespace

std::optional<std::string> schema_failure(const nlohmann::json& schema_doc, const nlohmann::json& doc) {
  valijson::Schema schema;
  try {
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter schema_adapter(schema_doc);
    parser.populateSchema(schema_adapter, schema);
  } catch (const std::exception& e) {
    return std::string("the schema is not a JSON Schema: ") + e.what();
  }
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter target(doc);
  if (validator.validate(schema, target, &results)) return std::nullopt;
  // valijson reports every level of a failure; the deepest one says what is wrong.
  valijson::ValidationResults::Error deepest;
  valijson::ValidationResults::Error e;
  bool first = true;
  while (results.popError(e)) {
    if (first || e.context.size() > deepest.context.size()) deepest = e;
    first = false;
  }
  return pointer(deepest.context) + ": " + deepest.description;
}

}  // namespace merian::render
