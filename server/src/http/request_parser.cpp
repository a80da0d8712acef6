#include "http/request_parser.h"

#include <cctype>

namespace merian::server {
namespace {

// tchar (RFC 9110 §5.6.2).
bool is_tchar(unsigned char c) {
  if (std::isalnum(c)) return true;
  switch (c) {
    case '!': case '#': case '$': case '%': case '&': case '\'': case '*': case '+': case '-': case '.':
    case '^': case '_': case '`': case '|': case '~': return true;
    default: return false;
  }
}

bool is_token(std::string_view s) {
  if (s.empty()) return false;
  for (unsigned char c : s)
    if (!is_tchar(c)) return false;
  return true;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string_view trim_ows(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

ParseResult incomplete(size_t skipped) {
  ParseResult r;
  r.consumed = skipped;
  return r;
}

ParseResult error(int status, std::string reason) {
  ParseResult r;
  r.kind = ParseResult::kError;
  r.status = status;
  r.reason = std::move(reason);
  return r;
}

// The path part of an origin-form or absolute-form target (RFC 9112 §3.2).
std::string_view path_of(std::string_view target) {
  for (std::string_view scheme : {"http://", "https://"}) {
    if (target.size() >= scheme.size() && iequals(target.substr(0, scheme.size()), scheme)) {
      std::string_view rest = target.substr(scheme.size());
      auto slash = rest.find_first_of("/?");
      if (slash == std::string_view::npos) return "/";
      return rest[slash] == '?' ? std::string_view("/") : rest.substr(slash);
    }
  }
  return target;
}

// Fills path and params; a non-empty return is the reason for a 400.
std::string decode_target(Request& req) {
  std::string_view t = path_of(req.target);
  std::string_view query;
  if (auto q = t.find('?'); q != std::string_view::npos) {
    query = t.substr(q + 1);
    t = t.substr(0, q);
  }
  req.raw_path.assign(t);
  if (!percent_decode(t, false, req.path)) return "malformed percent-encoding in path";
  if (!valid_utf8(req.path)) return "invalid UTF-8 in path";
  if (has_control(req.path)) return "control character in path";
  size_t start = 0;
  while (start < query.size()) {
    size_t end = query.find('&', start);
    if (end == std::string_view::npos) end = query.size();
    std::string_view item = query.substr(start, end - start);
    start = end + 1;
    if (item.empty()) continue;
    auto eq = item.find('=');
    std::string key, value;
    if (!percent_decode(item.substr(0, eq), true, key) ||
        (eq != std::string_view::npos && !percent_decode(item.substr(eq + 1), true, value)))
      return "malformed percent-encoding in query";
    if (!valid_utf8(key) || !valid_utf8(value)) return "invalid UTF-8 in query";
    if (has_control(key) || has_control(value)) return "control character in query";
    req.params.emplace(std::move(key), std::move(value));
  }
  return {};
}

}  // namespace

bool percent_decode(std::string_view in, bool plus_is_space, std::string& out) {
  out.clear();
  out.reserve(in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    char c = in[i];
    if (c == '%') {
      if (i + 2 >= in.size()) return false;
      int hi = hex_value(in[i + 1]), lo = hex_value(in[i + 2]);
      if (hi < 0 || lo < 0) return false;
      out.push_back(static_cast<char>(hi * 16 + lo));
      i += 2;
    } else if (c == '+' && plus_is_space) {
      out.push_back(' ');
    } else {
      out.push_back(c);
    }
  }
  return true;
}

bool valid_utf8(std::string_view s) {
  size_t i = 0;
  while (i < s.size()) {
    auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    size_t n;
    uint32_t cp;
    if (c >= 0xC2 && c <= 0xDF) n = 1, cp = c & 0x1F;
    else if (c >= 0xE0 && c <= 0xEF) n = 2, cp = c & 0x0F;
    else if (c >= 0xF0 && c <= 0xF4) n = 3, cp = c & 0x07;
    else return false;
    if (i + n >= s.size()) return false;
    for (size_t k = 1; k <= n; ++k) {
      auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    if ((n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10FFFF)) || (cp >= 0xD800 && cp <= 0xDFFF))
      return false;
    i += n + 1;
  }
  return true;
}

bool has_control(std::string_view s) {
  for (unsigned char c : s)
    if (c < 0x20 || c == 0x7F) return true;
  return false;
}

ParseResult parse_request(std::string_view buf, Request& out, const ParseLimits& limits) {
  // Empty lines before a request line are ignored (RFC 9112 §2.2).
  size_t start = 0;
  while (start < buf.size() && (buf[start] == '\r' || buf[start] == '\n')) {
    if (buf[start] == '\r' && (start + 1 >= buf.size() || buf[start + 1] != '\n')) break;
    ++start;
  }
  if (start == buf.size()) return incomplete(start);

  // End of the head: an empty line (CRLF CRLF, or bare LF tolerated as a line end).
  size_t head_end = std::string_view::npos, body_start = 0;
  for (size_t i = buf.find('\n', start); i != std::string_view::npos; i = buf.find('\n', i + 1)) {
    if (i + 1 < buf.size() && buf[i + 1] == '\n') {
      head_end = i + 1, body_start = i + 2;
      break;
    }
    if (i + 2 < buf.size() && buf[i + 1] == '\r' && buf[i + 2] == '\n') {
      head_end = i + 1, body_start = i + 3;
      break;
    }
  }
  if (head_end == std::string_view::npos) {
    size_t first_lf = buf.find('\n', start);
    size_t line_len = (first_lf == std::string_view::npos ? buf.size() : first_lf) - start;
    if (line_len > limits.max_target_bytes + 64) return error(414, "request line longer than " + std::to_string(limits.max_target_bytes + 64) + " bytes");
    if (buf.size() - start > limits.max_head_bytes)
      return error(431, "request head longer than " + std::to_string(limits.max_head_bytes) + " bytes");
    return incomplete(0);
  }
  if (head_end - start > limits.max_head_bytes)
    return error(431, "request head longer than " + std::to_string(limits.max_head_bytes) + " bytes");

  std::string_view head = buf.substr(start, head_end - start);
  auto next_line = [&](std::string_view& line) {
    auto lf = head.find('\n');
    line = head.substr(0, lf);
    head.remove_prefix(lf == std::string_view::npos ? head.size() : lf + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line.find('\r') == std::string_view::npos;
  };

  std::string_view line;
  if (!next_line(line)) return error(400, "bare CR in request line");
  auto sp1 = line.find(' ');
  auto sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos || line.find(' ', sp2 + 1) != std::string_view::npos)
    return error(400, "malformed request line (expected METHOD SP TARGET SP HTTP/1.1)");
  std::string_view method = line.substr(0, sp1), target = line.substr(sp1 + 1, sp2 - sp1 - 1),
                   version = line.substr(sp2 + 1);
  // Kept even when refused, for the access log (which escapes them).
  out.method.assign(method.substr(0, 64));
  out.target.assign(target.substr(0, limits.max_target_bytes));
  if (!is_token(method) || method.size() > 32) return error(400, "malformed method");
  if (target.empty()) return error(400, "empty request target");
  if (target.size() > limits.max_target_bytes)
    return error(414, "request target longer than " + std::to_string(limits.max_target_bytes) + " bytes");
  for (unsigned char c : target)
    if (c <= 0x20 || c == 0x7F) return error(400, "control character in request target");
  if (version == "HTTP/1.1") out.minor_version = 1;
  else if (version == "HTTP/1.0") out.minor_version = 0;
  else if (version.size() == 8 && version.substr(0, 5) == "HTTP/" && std::isdigit(static_cast<unsigned char>(version[5])) &&
           version[6] == '.' && std::isdigit(static_cast<unsigned char>(version[7])))
    // A client's choice, so a 4xx (the server is fine) rather than 505.
    return error(400, "HTTP version " + std::string(version.substr(5)) + " not supported (HTTP/1.1 and 1.0 are)");
  else return error(400, "malformed HTTP version");

  int hosts = 0;
  bool keep_alive = out.minor_version == 1, chunked = false;
  std::string content_length;
  while (!head.empty()) {
    if (!next_line(line)) return error(400, "bare CR in a header field");
    if (line.empty()) break;
    if (line[0] == ' ' || line[0] == '\t') return error(400, "obsolete line folding in header fields");
    auto colon = line.find(':');
    if (colon == std::string_view::npos || !is_token(line.substr(0, colon)))
      return error(400, "malformed header field");
    std::string_view value = trim_ows(line.substr(colon + 1));
    for (unsigned char c : value)
      if ((c < 0x20 && c != '\t') || c == 0x7F) return error(400, "control character in a header field");
    if (out.headers.size() >= limits.max_fields)
      return error(431, "more than " + std::to_string(limits.max_fields) + " header fields");
    std::string name(line.substr(0, colon));
    for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (name == "host") ++hosts;
    else if (name == "content-length") {
      if (value.empty() || value.size() > 18 || value.find_first_not_of("0123456789") != std::string_view::npos)
        return error(400, "malformed Content-Length");
      if (!content_length.empty() && content_length != value) return error(400, "conflicting Content-Length");
      content_length.assign(value);
    } else if (name == "transfer-encoding") {
      chunked = true;
    } else if (name == "connection") {
      size_t s = 0;
      while (s <= value.size()) {
        size_t e = value.find(',', s);
        if (e == std::string_view::npos) e = value.size();
        std::string_view opt = trim_ows(value.substr(s, e - s));
        if (iequals(opt, "close")) keep_alive = false;
        else if (iequals(opt, "keep-alive") && out.minor_version == 0) keep_alive = true;
        s = e + 1;
      }
    }
    out.headers.emplace_back(std::move(name), std::string(value));
  }
  if (out.minor_version == 1 && hosts == 0) return error(400, "missing Host header (RFC 9112 §3.2)");
  if (hosts > 1) return error(400, "more than one Host header");

  out.has_body = chunked || (!content_length.empty() && content_length.find_first_not_of('0') != std::string::npos);
  out.keep_alive = keep_alive && !out.has_body;

  ParseResult r;
  r.kind = ParseResult::kComplete;
  r.consumed = body_start;
  if (auto why = decode_target(out); !why.empty()) {
    r.status = 400;
    r.reason = std::move(why);
  }
  return r;
}

}  // namespace merian::server
