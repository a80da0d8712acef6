#include "http/access_log.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "http/http_util.h"
#include "http/request_parser.h"

namespace merian::server {

std::string escape_invalid_utf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  size_t i = 0;
  while (i < s.size()) {
    auto c = static_cast<unsigned char>(s[i]);
    size_t n = c < 0x80 ? 1 : c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : 2;
    if (i + n <= s.size() && valid_utf8(s.substr(i, n)) && (c < 0x80 || c >= 0xC2)) {
      out.append(s.substr(i, n));
      i += n;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
      ++i;
    }
  }
  return out;
}

std::string access_log_line(const Exchange& x) {
  auto now = std::chrono::system_clock::now();
  time_t secs = std::chrono::system_clock::to_time_t(now);
  auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  struct tm tm;
  gmtime_r(&secs, &tm);
  char when[64];
  std::snprintf(when, sizeof when, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  nlohmann::json j = {{"time", when},
                      {"remote", x.request.remote_addr},
                      {"method", escape_invalid_utf8(x.request.method)},
                      {"target", escape_invalid_utf8(x.request.target)},
                      {"status", x.status},
                      {"route", route_name(x.route)},
                      {"bytes", x.body_bytes},
                      {"ms", std::round(x.seconds * 1e6) / 1e3}};
  return dump_json(j) + "\n";
}

void write_access_log(const Exchange& x) {
  std::string line = access_log_line(x);
  [[maybe_unused]] auto n = ::write(2, line.data(), line.size());
}

}  // namespace merian::server
