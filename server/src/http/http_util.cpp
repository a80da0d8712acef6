#include "http/http_util.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>

#include <zlib.h>

namespace merian::server {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string_view strip_weak(std::string_view tag) {
  if (tag.size() >= 2 && tag[0] == 'W' && tag[1] == '/') tag.remove_prefix(2);
  return tag;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

}  // namespace

bool etag_matches(std::string_view header, std::string_view etag) {
  std::string_view want = strip_weak(etag);
  size_t start = 0;
  while (start <= header.size()) {
    size_t end = header.find(',', start);
    if (end == std::string_view::npos) end = header.size();
    std::string_view tag = trim(header.substr(start, end - start));
    if (tag == "*" || (!tag.empty() && strip_weak(tag) == want)) return true;
    start = end + 1;
  }
  return false;
}

bool accepts_gzip(std::string_view header) {
  std::optional<double> gzip_q, star_q;
  size_t start = 0;
  while (start <= header.size()) {
    size_t end = header.find(',', start);
    if (end == std::string_view::npos) end = header.size();
    std::string_view item = trim(header.substr(start, end - start));
    start = end + 1;
    if (item.empty()) continue;
    std::string_view coding = item;
    double q = 1;
    if (auto semi = item.find(';'); semi != std::string_view::npos) {
      coding = trim(item.substr(0, semi));
      std::string_view param = trim(item.substr(semi + 1));
      if (param.size() >= 2 && (param[0] == 'q' || param[0] == 'Q') && param[1] == '=')
        q = std::strtod(std::string(param.substr(2)).c_str(), nullptr);
    }
    if (iequals(coding, "gzip") || iequals(coding, "x-gzip")) gzip_q = q;
    else if (coding == "*") star_q = q;
  }
  if (gzip_q) return *gzip_q > 0;
  return star_q && *star_q > 0;
}

std::optional<std::string> gzip(std::string_view data, int level) {
  z_stream zs{};
  // windowBits 15 + 16: zlib writes the gzip wrapper instead of the zlib one.
  if (deflateInit2(&zs, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) return std::nullopt;
  std::string out;
  out.resize(deflateBound(&zs, static_cast<uLong>(data.size())) + 32);
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  int rc = deflate(&zs, Z_FINISH);
  size_t written = zs.total_out;
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) return std::nullopt;
  out.resize(written);
  return out;
}

uint64_t fnv1a64(std::string_view data) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

std::string hex64(uint64_t v) {
  static const char* digits = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<size_t>(i)] = digits[v & 15];
  return s;
}

ByteRange parse_range(std::string_view h, uint64_t size) {
  ByteRange r;
  h = trim(h);
  if (h.substr(0, 6) != "bytes=") return r;
  std::string_view spec = trim(h.substr(6));
  if (spec.find(',') != std::string_view::npos) return r;
  auto dash = spec.find('-');
  if (dash == std::string_view::npos) return r;
  auto number = [](std::string_view s, uint64_t& out) {
    if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string_view::npos) return false;
    out = std::strtoull(std::string(s).c_str(), nullptr, 10);
    return true;
  };
  std::string_view a = trim(spec.substr(0, dash)), b = trim(spec.substr(dash + 1));
  uint64_t first = 0, last = 0;
  if (a.empty()) {  // suffix: the last N bytes
    if (!number(b, last)) return r;
    if (last == 0 || size == 0) return {ByteRange::kUnsatisfiable, 0, 0};
    return {ByteRange::kSatisfiable, size - std::min(last, size), size - 1};
  }
  if (!number(a, first)) return r;
  if (b.empty()) last = UINT64_MAX;
  else if (!number(b, last) || last < first) return r;
  if (first >= size) return {ByteRange::kUnsatisfiable, 0, 0};
  return {ByteRange::kSatisfiable, first, std::min(last, size - 1)};
}

std::string dump_json(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

Response bytes_response(int status, std::shared_ptr<const std::string> body, const std::string& content_type) {
  Response res;
  res.status = status;
  res.set_header("Content-Type", content_type);
  res.body = std::move(body);
  return res;
}

Response json_response(int status, const nlohmann::json& body) {
  return bytes_response(status, std::make_shared<const std::string>(dump_json(body) + "\n"), "application/json");
}

Response error_response(int status, const std::string& reason) {
  Response res = json_response(status, {{"error", status_text(status)}, {"reason", reason}});
  res.set_header("Cache-Control", "no-store");
  return res;
}

std::string status_text(int status) {
  switch (status) {
    case 400: return "bad request";
    case 403: return "forbidden";
    case 404: return "not found";
    case 405: return "method not allowed";
    case 413: return "payload too large";
    case 408: return "request timeout";
    case 414: return "uri too long";
    case 416: return "range not satisfiable";
    case 431: return "request header fields too large";
    case 505: return "http version not supported";
    case 500: return "internal server error";
    case 503: return "service unavailable";
    default: return status >= 500 ? "server error" : "client error";
  }
}

}  // namespace merian::server
