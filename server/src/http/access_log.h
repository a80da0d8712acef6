// The access log: one JSON object per line on stderr, written with a single
// write(2) so that lines from several I/O threads never interleave. Request bytes
// are echoed safely: invalid UTF-8 becomes the text \xNN, control characters are
// JSON-escaped (\u000a), so a log line is always one line of valid JSON.
#pragma once
#include <string>
#include <string_view>

#include "http/http_server.h"

namespace merian::server {

// `s` as valid UTF-8, each byte of an invalid sequence written as the text \xNN.
std::string escape_invalid_utf8(std::string_view s);

std::string access_log_line(const Exchange& x);
void write_access_log(const Exchange& x);

}  // namespace merian::server
