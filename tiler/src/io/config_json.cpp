#include "config_json.h"

namespace merian {

Result<nlohmann::json> parse_config_object(const std::string& text, const std::string& what) {
  using R = Result<nlohmann::json>;
  auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    // parse again for the parser's own message (line, column, token)
    try {
      (void)nlohmann::json::parse(text);
    } catch (const std::exception& e) {
      return R::failure(what + ": not JSON: " + e.what());
    }
  }
  if (!j.is_object()) return R::failure(what + ": the top level must be an object");
  return R::success(std::move(j));
}

}  // namespace merian
