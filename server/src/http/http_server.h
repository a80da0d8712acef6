// The HTTP/1.1 server core: a few event loops (epoll, one per I/O thread) own all
// connections, so an idle keep-alive connection or a slow client costs a file
// descriptor and a buffer, never a thread. Deadlines are per request, not per
// recv(): the whole request head must arrive within header_timeout (slowloris),
// an idle keep-alive connection is closed after idle_timeout, and a response that
// makes no progress for send_timeout is dropped. Pipelined requests are answered
// one after another in order (RFC 9112 §9.3.2). Routes answer synchronously on the
// loop thread, or later from any thread through their Reply (thumbnails), while
// the loop goes on serving everyone else.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "http/message.h"
#include "http/request_parser.h"

namespace merian::server {

struct CoreOptions {
  std::string host = "127.0.0.1";
  int port = 0;  // 0: an ephemeral port
  int io_threads = 0;  // 0: one per core
  int header_timeout_ms = 10000;
  int idle_timeout_ms = 60000;
  int send_timeout_ms = 30000;
  int max_connections = 16384;
  ParseLimits limits;
  // Sent with every response (CORS).
  std::vector<std::pair<std::string, std::string>> default_headers;
};

struct Mailbox;

// The way back for one request's response. send() exactly once, from any thread;
// a Reply dropped without sending answers 500, so no request is left hanging.
class Reply {
 public:
  // `id` names the connection, `seq` the request on it: a late reply never reaches
  // a later request.
  Reply(std::shared_ptr<Mailbox> box, uint64_t id, uint64_t seq) : box_(std::move(box)), id_(id), seq_(seq) {}
  Reply(Reply&&) = default;
  Reply& operator=(Reply&&) = default;
  ~Reply();
  void send(Response response);

 private:
  std::shared_ptr<Mailbox> box_;
  uint64_t id_ = 0, seq_ = 0;
};

// What the access log and /metrics learn once a response has been written.
struct Exchange {
  const Request& request;  // method/target empty when the head could not be parsed
  int status;
  Route route;
  uint64_t body_bytes;  // body bytes written (0 for HEAD and 304)
  double seconds;       // from the complete head to the last byte handed to the kernel
};

using Handler = std::function<void(Request&, Reply)>;
using Observer = std::function<void(const Exchange&)>;

class HttpServer {
 public:
  HttpServer(CoreOptions options, Handler handler, Observer observer);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds and listens; returns the port, -1 on failure (errno-style reason in error()).
  int bind();
  const std::string& error() const { return error_; }
  // Runs the loops until stop(); then finishes the requests in flight (at most
  // 10 s) and returns. False if it could not start.
  bool run();
  // Safe from any thread and from a signal-waiting thread.
  void stop();

  int in_flight() const { return in_flight_.load(); }
  int connections() const { return connections_.load(); }

 private:
  struct Loop;
  friend struct Loop;
  CoreOptions options_;
  Handler handler_;
  Observer observer_;
  int listen_fd_ = -1;
  std::string error_;
  std::vector<std::unique_ptr<Loop>> loops_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> in_flight_{0};
  std::atomic<int> connections_{0};
  std::atomic<unsigned> next_loop_{0};  // round-robin dealing of new connections
};

// The status line's reason phrase (RFC 9110 §15).
const char* reason_phrase(int status);

}  // namespace merian::server
