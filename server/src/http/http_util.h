// Small HTTP pieces shared by the routes: conditional requests (RFC 9110 §13),
// content negotiation for gzip (RFC 9110 §12.5.3), byte ranges (RFC 9110 §14),
// JSON bodies and errors.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "http/message.h"

namespace merian::server {

// If-None-Match uses the weak comparison (RFC 9110 §13.1.2): W/ prefixes ignored.
bool etag_matches(std::string_view if_none_match, std::string_view etag);

// True when Accept-Encoding admits gzip with q > 0 (explicitly or through '*').
bool accepts_gzip(std::string_view accept_encoding);

// gzip (RFC 1952) of `data` with zlib; nullopt on a zlib failure.
std::optional<std::string> gzip(std::string_view data, int level = 6);

uint64_t fnv1a64(std::string_view data);
std::string hex64(uint64_t v);

// A single byte range of a representation of `size` bytes (RFC 9110 §14.1.2).
struct ByteRange {
  enum Kind { kNone, kSatisfiable, kUnsatisfiable } kind = kNone;
  uint64_t first = 0, last = 0;  // inclusive, when satisfiable
};
// kNone for a missing, malformed or multi-range header (then the whole
// representation is sent, as §14.2 allows); kUnsatisfiable when no byte of it
// lies within the representation (→ 416).
ByteRange parse_range(std::string_view range_header, uint64_t size);

// JSON text that never throws: invalid UTF-8 (say, echoed from a request) is
// replaced by U+FFFD, control characters are escaped.
std::string dump_json(const nlohmann::json& j);

Response bytes_response(int status, std::shared_ptr<const std::string> body, const std::string& content_type);
Response json_response(int status, const nlohmann::json& body);
// {"error": "<status text>", "reason": "<why>"}; never cached.
Response error_response(int status, const std::string& reason);

std::string status_text(int status);

}  // namespace merian::server
