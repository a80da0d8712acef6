// Small HTTP pieces shared by the routes: conditional requests (RFC 9110 §13),
// content negotiation for gzip (RFC 9110 §12.5.3), JSON bodies and errors.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace merian::server {

// If-None-Match uses the weak comparison (RFC 9110 §13.1.2): W/ prefixes ignored.
bool etag_matches(std::string_view if_none_match, std::string_view etag);

// True when Accept-Encoding admits gzip with q > 0 (explicitly or through '*').
bool accepts_gzip(std::string_view accept_encoding);

// gzip (RFC 1952) of `data` with zlib; nullopt on a zlib failure.
std::optional<std::string> gzip(std::string_view data, int level = 6);

uint64_t fnv1a64(std::string_view data);
std::string hex64(uint64_t v);

// The body goes out through a content provider with a known length: cpp-httplib
// 0.11 then leaves it alone, whereas a plain body of a text type would be
// compressed by the library itself (brotli first, ignoring q-values) behind our
// back and without changing the ETag.
void send_bytes(httplib::Response& res, int status, std::shared_ptr<const std::string> body,
                const std::string& content_type);
void send_json(httplib::Response& res, int status, const nlohmann::json& body);
// {"error": "<status text>", "reason": "<why>"}; never cached.
void send_error(httplib::Response& res, int status, const std::string& reason);

std::string status_text(int status);

}  // namespace merian::server
