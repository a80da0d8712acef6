// HTTP/1.1 request heads (RFC 9112 §2–§3, §6–§9), parsed from the bytes a
// connection has buffered. Strict where leniency has bitten servers before: bare
// CR, obsolete line folding, whitespace before ':' and conflicting Content-Length
// are errors (RFC 9112 §2.2, §5.1, §5.2, §6.3) rather than guesses. Request bodies
// are never read: a request announcing one is answered and its connection closed.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

#include "http/message.h"

namespace merian::server {

struct ParseLimits {
  size_t max_head_bytes = 16384;  // request line + fields; beyond: 431
  size_t max_target_bytes = 8192; // beyond: 414
  size_t max_fields = 100;        // beyond: 431
};

struct ParseResult {
  enum Kind { kIncomplete, kComplete, kError } kind = kIncomplete;
  size_t consumed = 0;  // bytes of the buffer this request used (kComplete)
  // kError: the head cannot be framed (answer, then close). kComplete with
  // reject_status != 0: the head is well framed but its target is not acceptable
  // (bad percent-encoding, invalid UTF-8, control characters): answer it and go on.
  int status = 0;
  std::string reason;
};

ParseResult parse_request(std::string_view buffer, Request& out, const ParseLimits& limits = {});

// Percent-decoding (RFC 3986 §2.1); `plus_is_space` for query components
// (application/x-www-form-urlencoded). False on a malformed escape.
bool percent_decode(std::string_view in, bool plus_is_space, std::string& out);

// Well-formed UTF-8 (RFC 3629: no overlongs, no surrogates, at most U+10FFFF).
bool valid_utf8(std::string_view s);

// A C0 control or DEL.
bool has_control(std::string_view s);

}  // namespace merian::server
