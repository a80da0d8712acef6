// HTTP/1.1 messages as the server core hands them to the routes and takes them
// back (RFC 9110 semantics, RFC 9112 framing). A response body is either bytes in
// memory or a byte range of an open file, which the core streams with sendfile(2)
// so that a large file never sits in memory.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace merian::server {

// An open file descriptor, closed when the last owner lets go.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  ~Fd();
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// The route for metrics and the access log (a fixed set keeps /metrics bounded).
enum class Route : int {
  kHealthz, kMetrics, kThumbnail, kTileset, kTilesetList, kStyles, kShaders, kVendor, kMount, kClient,
  kOther,  // no route: errors the core answers itself, unknown methods, OPTIONS
  kCount
};
const char* route_name(Route r);

struct Request {
  std::string method;  // as sent (methods are case-sensitive, RFC 9110 §9.1)
  std::string target;  // the raw request target
  std::string raw_path;  // target's path part, still percent-encoded
  std::string path;      // percent-decoded, valid UTF-8 without control characters
  std::multimap<std::string, std::string> params;  // decoded query parameters
  std::vector<std::pair<std::string, std::string>> headers;  // names lower-cased
  int minor_version = 1;
  bool keep_alive = true;
  bool has_body = false;  // Content-Length > 0 or Transfer-Encoding: never read
  std::string remote_addr;

  // The value of the first field named `lower_name`, or nullptr.
  const std::string* header(std::string_view lower_name) const;
  bool has_header(std::string_view lower_name) const { return header(lower_name) != nullptr; }
};

struct Response {
  int status = 200;
  std::vector<std::pair<std::string, std::string>> headers;
  std::shared_ptr<const std::string> body;  // in-memory body (may be null: empty)
  std::shared_ptr<const Fd> file;           // or a file range, streamed
  uint64_t file_offset = 0, file_length = 0;
  bool close = false;  // close the connection after this response
  Route route = Route::kOther;  // for /metrics and the access log

  void set_header(std::string name, std::string value);
  uint64_t body_size() const { return file ? file_length : (body ? body->size() : 0); }
};


}  // namespace merian::server
