#include "http/http_server.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <deque>
#include <mutex>
#include <unordered_map>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/sendfile.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include "http/http_util.h"

namespace merian::server {

using Clock = std::chrono::steady_clock;

// Responses finished on other threads, waiting for their loop to write them.
struct Mailbox {
  std::mutex mutex;
  struct Item {
    uint64_t id, seq;
    Response response;
  };
  std::vector<Item> items;
  // Connections accepted by another loop and dealt to this one: descriptor, peer.
  std::vector<std::pair<int, std::string>> adopted;
  int event_fd = -1;
  bool open = true;
};

namespace {

// The request being dispatched on this thread: a Reply sent before the route
// returns is written at once, without a trip through the mailbox.
struct SyncSlot {
  const Mailbox* box = nullptr;
  uint64_t id = 0, seq = 0;
  std::optional<Response>* out = nullptr;
};
thread_local SyncSlot t_sync;

constexpr uint64_t kListenerId = 0, kWakeId = 1;
constexpr int kTickMs = 100;
constexpr int kLingerMs = 2000;
constexpr int kStopGraceMs = 10000;
constexpr size_t kReadChunk = 16384;
constexpr int kMaxPipelinedPerTurn = 32;

// RFC 9110 §6.6.1 wants a Date from an origin server with a clock; formatting it
// once a second per thread keeps it off the per-request path.
const std::string& http_date() {
  thread_local time_t last = 0;
  thread_local std::string text;
  time_t now = time(nullptr);
  if (now != last) {
    last = now;
    struct tm tm;
    gmtime_r(&now, &tm);
    char buf[64];
    strftime(buf, sizeof buf, "%a, %d %b %Y %H:%M:%S GMT", &tm);
    text = buf;
  }
  return text;
}

void wake(int fd) {
  uint64_t one = 1;
  [[maybe_unused]] auto n = ::write(fd, &one, sizeof one);
}

}  // namespace

Reply::~Reply() {
  if (box_) send(error_response(500, "the route gave no response"));
}

void Reply::send(Response response) {
  if (!box_) return;
  auto box = std::move(box_);
  box_ = nullptr;
  if (t_sync.box == box.get() && t_sync.id == id_ && t_sync.seq == seq_ && t_sync.out && !*t_sync.out) {
    t_sync.out->emplace(std::move(response));
    return;
  }
  std::lock_guard lock(box->mutex);
  if (!box->open) return;
  box->items.push_back(Mailbox::Item{id_, seq_, std::move(response)});
  wake(box->event_fd);
}

const char* reason_phrase(int status) {
  switch (status) {
    case 200: return "OK";
    case 204: return "No Content";
    case 206: return "Partial Content";
    case 304: return "Not Modified";
    case 400: return "Bad Request";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 413: return "Content Too Large";
    case 414: return "URI Too Long";
    case 416: return "Range Not Satisfiable";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 501: return "Not Implemented";
    case 503: return "Service Unavailable";
    case 505: return "HTTP Version Not Supported";
    default: return status < 400 ? "OK" : status < 500 ? "Client Error" : "Server Error";
  }
}

struct Conn {
  enum State { kRead, kHandle, kWrite, kLinger } state = kRead;
  uint64_t id = 0;
  uint64_t seq = 0;  // requests begun on this connection
  int fd = -1;
  std::string remote;
  std::string in;  // bytes received and not yet parsed
  bool peer_closed = false;
  Request req;
  Response res;
  bool head_only = false;
  std::string out;  // serialized head (and small bodies)
  size_t out_off = 0;
  uint64_t body_off = 0;  // into res.body
  uint64_t file_pos = 0, file_end = 0;
  uint64_t body_sent = 0;
  uint32_t events = 0;
  Clock::time_point request_start, head_done, deadline, last_progress;
  bool deadline_is_idle = true;
  bool counted = false;  // in in_flight_
};

struct HttpServer::Loop {
  HttpServer& server;
  int epoll_fd = -1;
  std::shared_ptr<Mailbox> mailbox = std::make_shared<Mailbox>();
  std::unordered_map<uint64_t, std::unique_ptr<Conn>> conns;
  std::deque<uint64_t> ready;  // connections with buffered pipelined requests
  uint64_t next_id = 2;
  bool listening = true;
  bool accept_paused = false;
  Clock::time_point stop_deadline{};
  std::thread thread;

  explicit Loop(HttpServer& s) : server(s) {}
  ~Loop() {
    for (auto& [id, c] : conns) ::close(c->fd);
    if (epoll_fd >= 0) ::close(epoll_fd);
    std::lock_guard lock(mailbox->mutex);
    mailbox->open = false;
    for (auto& a : mailbox->adopted) ::close(a.first);
    if (mailbox->event_fd >= 0) ::close(mailbox->event_fd);
  }

  bool init() {
    epoll_fd = epoll_create1(EPOLL_CLOEXEC);
    mailbox->event_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (epoll_fd < 0 || mailbox->event_fd < 0) return false;
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.u64 = kWakeId;
    if (epoll_ctl(epoll_fd, EPOLL_CTL_ADD, mailbox->event_fd, &ev) != 0) return false;
    // EPOLLEXCLUSIVE: one loop wakes per new connection, not all of them.
    ev.events = EPOLLIN | EPOLLEXCLUSIVE;
    ev.data.u64 = kListenerId;
    return epoll_ctl(epoll_fd, EPOLL_CTL_ADD, server.listen_fd_, &ev) == 0;
  }

  void set_events(Conn& c, uint32_t events) {
    if (c.events == events) return;
    epoll_event ev{};
    ev.events = events;
    ev.data.u64 = c.id;
    epoll_ctl(epoll_fd, EPOLL_CTL_MOD, c.fd, &ev);
    c.events = events;
  }

  void run() {
    epoll_event events[256];
    auto next_tick = Clock::now();
    while (true) {
      bool stopping = server.stopping_.load();
      if (stopping && listening) begin_stop();
      if (stopping && (conns.empty() || Clock::now() > stop_deadline)) break;
      int timeout = ready.empty() ? kTickMs : 0;
      int n = epoll_wait(epoll_fd, events, 256, timeout);
      if (n < 0 && errno != EINTR) break;
      for (int i = 0; i < n; ++i) {
        uint64_t id = events[i].data.u64;
        if (id == kListenerId) accept_all();
        else if (id == kWakeId) drain_mailbox();
        else if (auto it = conns.find(id); it != conns.end()) on_event(*it->second, events[i].events);
      }
      for (size_t k = ready.size(); k > 0; --k) {
        uint64_t id = ready.front();
        ready.pop_front();
        if (auto it = conns.find(id); it != conns.end() && it->second->state == Conn::kRead) process(*it->second);
      }
      if (auto now = Clock::now(); now >= next_tick) {
        resume_accepting();
        check_deadlines(now);
        next_tick = now + std::chrono::milliseconds(kTickMs);
      }
    }
  }

  void begin_stop() {
    listening = false;
    if (!accept_paused) epoll_ctl(epoll_fd, EPOLL_CTL_DEL, server.listen_fd_, nullptr);
    stop_deadline = Clock::now() + std::chrono::milliseconds(kStopGraceMs);
    std::vector<uint64_t> idle;
    for (auto& [id, c] : conns)
      if (c->state == Conn::kRead && c->in.empty()) idle.push_back(id);
    for (auto id : idle) close_conn(*conns[id]);
  }

  // Accepts what is pending and deals the connections out round-robin over the
  // loops: the listener wakes whichever loop is idle, and without dealing one loop
  // could end up with every connection while the others sit idle.
  void accept_all() {
    auto& loops = server.loops_;
    for (int k = 0; k < 64; ++k) {
      sockaddr_storage addr{};
      socklen_t len = sizeof addr;
      int fd = accept4(server.listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) {
        // Out of descriptors: the listener stays readable, so stop watching it for
        // a tick rather than spin on it.
        if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) pause_accepting();
        return;
      }
      if (server.connections_.load() >= server.options_.max_connections) {
        ::close(fd);
        continue;
      }
      server.connections_.fetch_add(1);
      char host[INET6_ADDRSTRLEN] = "";
      if (addr.ss_family == AF_INET)
        inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(&addr)->sin_addr, host, sizeof host);
      else if (addr.ss_family == AF_INET6)
        inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(&addr)->sin6_addr, host, sizeof host);
      Loop* to = loops[server.next_loop_.fetch_add(1) % loops.size()].get();
      if (to == this) {
        adopt(fd, host);
        continue;
      }
      std::lock_guard lock(to->mailbox->mutex);
      if (!to->mailbox->open) {
        ::close(fd);
        server.connections_.fetch_sub(1);
        continue;
      }
      to->mailbox->adopted.emplace_back(fd, host);
      wake(to->mailbox->event_fd);
    }
  }

  void adopt(int fd, std::string remote) {
    if (!listening) {  // stopping: no new connections
      ::close(fd);
      server.connections_.fetch_sub(1);
      return;
    }
    int yes = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
    auto c = std::make_unique<Conn>();
    c->id = next_id++;
    c->fd = fd;
    c->remote = std::move(remote);
    c->events = EPOLLIN | EPOLLRDHUP;
    epoll_event ev{};
    ev.events = c->events;
    ev.data.u64 = c->id;
    if (epoll_ctl(epoll_fd, EPOLL_CTL_ADD, fd, &ev) != 0) {
      ::close(fd);
      server.connections_.fetch_sub(1);
      return;
    }
    arm_idle(*c, Clock::now());
    uint64_t id = c->id;
    conns.emplace(id, std::move(c));
    // Bytes may have arrived before the descriptor joined this epoll set; level
    // triggering reports them on the next wait.
  }

  void pause_accepting() {
    if (!listening || accept_paused) return;
    epoll_ctl(epoll_fd, EPOLL_CTL_DEL, server.listen_fd_, nullptr);
    accept_paused = true;
  }

  void resume_accepting() {
    if (!accept_paused || !listening) return;
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLEXCLUSIVE;
    ev.data.u64 = kListenerId;
    epoll_ctl(epoll_fd, EPOLL_CTL_ADD, server.listen_fd_, &ev);
    accept_paused = false;
  }

  void drain_mailbox() {
    uint64_t count;
    [[maybe_unused]] auto n = ::read(mailbox->event_fd, &count, sizeof count);
    std::vector<Mailbox::Item> items;
    std::vector<std::pair<int, std::string>> adopted;
    {
      std::lock_guard lock(mailbox->mutex);
      items.swap(mailbox->items);
      adopted.swap(mailbox->adopted);
    }
    for (auto& [fd, remote] : adopted) adopt(fd, std::move(remote));
    for (auto& item : items) {
      auto it = conns.find(item.id);
      if (it != conns.end() && it->second->state == Conn::kHandle && it->second->seq == item.seq) {
        start_write(*it->second, std::move(item.response));
        resume(item.id);
      }
    }
  }

  void arm_idle(Conn& c, Clock::time_point now) {
    c.deadline_is_idle = true;
    c.deadline = now + std::chrono::milliseconds(server.options_.idle_timeout_ms);
  }

  void on_event(Conn& c, uint32_t ev) {
    if (ev & EPOLLERR) return close_conn(c);
    switch (c.state) {
      case Conn::kRead:
        if (ev & (EPOLLIN | EPOLLRDHUP | EPOLLHUP)) {
          if (!read_some(c)) return;
          process(c);
        }
        break;
      case Conn::kWrite:
        if (ev & EPOLLOUT) {
          uint64_t id = c.id;
          write_some(c);
          resume(id);
        } else if (ev & EPOLLHUP) {
          close_conn(c);
        }
        break;
      case Conn::kLinger: {
        char buf[4096];
        ssize_t r;
        while ((r = ::recv(c.fd, buf, sizeof buf, 0)) > 0) {
        }
        if (r == 0 || (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK)) close_conn(c);
        break;
      }
      case Conn::kHandle: break;
    }
  }

  // False when the connection was closed.
  bool read_some(Conn& c) {
    // Bounded: pipelined requests are parsed before more is read.
    size_t cap = server.options_.limits.max_head_bytes + kReadChunk;
    char buf[kReadChunk];
    while (c.in.size() < cap) {
      ssize_t r = ::recv(c.fd, buf, sizeof buf, 0);
      if (r > 0) {
        if (c.in.empty()) c.request_start = Clock::now();
        c.in.append(buf, static_cast<size_t>(r));
        if (static_cast<size_t>(r) < sizeof buf) break;
        continue;
      }
      if (r == 0) {
        c.peer_closed = true;
        break;
      }
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      if (errno == EINTR) continue;
      close_conn(c);
      return false;
    }
    return true;
  }

  // Parses and answers buffered requests, in order, one at a time. `c` may be
  // closed (destroyed) by any step: the loop looks it up again after each.
  void process(Conn& c0) {
    const uint64_t id = c0.id;
    for (int turn = 0;; ++turn) {
      auto it = conns.find(id);
      if (it == conns.end()) return;
      Conn& c = *it->second;
      if (c.state != Conn::kRead) return;
      if (turn == kMaxPipelinedPerTurn) {
        ready.push_back(id);  // let the other connections have their turn
        return;
      }
      if (server.stopping_.load() && c.in.empty()) return close_conn(c);
      c.req = Request{};
      c.req.remote_addr = c.remote;
      ParseResult p = parse_request(c.in, c.req, server.options_.limits);
      if (p.kind == ParseResult::kIncomplete) {
        c.in.erase(0, p.consumed);  // leading empty lines
        if (c.peer_closed) return close_conn(c);
        auto now = Clock::now();
        if (c.in.empty()) {
          arm_idle(c, now);
        } else if (c.deadline_is_idle) {
          c.deadline_is_idle = false;
          c.deadline = c.request_start + std::chrono::milliseconds(server.options_.header_timeout_ms);
        }
        set_events(c, EPOLLIN | EPOLLRDHUP);
        return;
      }
      c.head_done = Clock::now();
      c.deadline_is_idle = true;
      begin_request(c);
      c.state = Conn::kHandle;
      if (p.kind == ParseResult::kError) {
        // The framing is lost: answer, then close.
        c.in.clear();
        c.req.keep_alive = false;
        Response r = error_response(p.status, p.reason);
        r.close = true;
        start_write(c, std::move(r));
        continue;
      }
      c.in.erase(0, p.consumed);
      if (!c.in.empty()) c.request_start = c.head_done;
      if (p.status != 0) start_write(c, error_response(p.status, p.reason));
      else dispatch(c);
    }
  }

  void begin_request(Conn& c) {
    ++c.seq;
    c.counted = true;
    server.in_flight_.fetch_add(1);
  }

  void dispatch(Conn& c) {
    std::optional<Response> sync;
    t_sync = SyncSlot{mailbox.get(), c.id, c.seq, &sync};
    uint64_t id = c.id;
    try {
      server.handler_(c.req, Reply(mailbox, c.id, c.seq));
    } catch (const std::exception& e) {
      if (!sync) sync = error_response(500, std::string("internal error: ") + e.what());
    } catch (...) {
      if (!sync) sync = error_response(500, "internal error");
    }
    t_sync = SyncSlot{};
    auto it = conns.find(id);
    if (it == conns.end()) return;
    if (sync) start_write(c, std::move(*sync));
    else set_events(c, 0);  // deferred: nothing to read or write until the reply comes
  }

  void start_write(Conn& c, Response res) {
    c.res = std::move(res);
    c.head_only = c.req.method == "HEAD";
    if (!c.req.keep_alive || c.peer_closed || server.stopping_.load()) c.res.close = true;
    int status = c.res.status;
    bool bodyless = status == 204 || status == 304 || (status >= 100 && status < 200);
    if (bodyless) {
      c.res.body.reset();
      c.res.file.reset();
    }
    std::string& out = c.out;
    out.clear();
    out.reserve(512);
    out += c.req.minor_version == 0 ? "HTTP/1.0 " : "HTTP/1.1 ";
    out += std::to_string(status);
    out += ' ';
    out += reason_phrase(status);
    out += "\r\nDate: ";
    out += http_date();
    out += "\r\n";
    auto add = [&](const std::string& k, const std::string& v) {
      out += k;
      out += ": ";
      out += v;
      out += "\r\n";
    };
    for (auto& [k, v] : server.options_.default_headers) add(k, v);
    for (auto& [k, v] : c.res.headers) add(k, v);
    // A 304 or 204 has no body and, here, no Content-Length (RFC 9110 §8.6, §15.4.5).
    if (!bodyless) add("Content-Length", std::to_string(c.res.body_size()));
    if (c.res.close) out += "Connection: close\r\n";
    else if (c.req.minor_version == 0) out += "Connection: keep-alive\r\n";
    out += "\r\n";
    c.out_off = 0;
    c.body_off = 0;
    c.body_sent = 0;
    if (c.head_only || bodyless) {
      c.res.body.reset();
      c.res.file.reset();
    } else if (c.res.body && c.res.body->size() <= 4096) {
      out += *c.res.body;  // one write for head and a small body
      c.body_sent = c.res.body->size();
      c.res.body.reset();
    }
    if (c.res.file) {
      c.file_pos = c.res.file_offset;
      c.file_end = c.res.file_offset + c.res.file_length;
    }
    c.state = Conn::kWrite;
    c.last_progress = Clock::now();
    write_some(c);
  }

  void write_some(Conn& c) {
    while (true) {
      ssize_t n = 0;
      if (c.out_off < c.out.size() || (c.res.body && c.body_off < c.res.body->size())) {
        iovec iov[2];
        int cnt = 0;
        if (c.out_off < c.out.size()) iov[cnt++] = {c.out.data() + c.out_off, c.out.size() - c.out_off};
        if (c.res.body && c.body_off < c.res.body->size())
          iov[cnt++] = {const_cast<char*>(c.res.body->data()) + c.body_off, c.res.body->size() - c.body_off};
        msghdr msg{};
        msg.msg_iov = iov;
        msg.msg_iovlen = static_cast<size_t>(cnt);
        n = ::sendmsg(c.fd, &msg, MSG_NOSIGNAL | (c.res.file ? MSG_MORE : 0));
        if (n > 0) {
          size_t left = static_cast<size_t>(n);
          size_t from_out = std::min(left, c.out.size() - c.out_off);
          c.out_off += from_out;
          left -= from_out;
          c.body_off += left;
          c.body_sent += left;
        }
      } else if (c.res.file && c.file_pos < c.file_end) {
        off_t pos = static_cast<off_t>(c.file_pos);
        size_t want = static_cast<size_t>(std::min<uint64_t>(c.file_end - c.file_pos, 1u << 20));
        n = ::sendfile(c.fd, c.res.file->get(), &pos, want);
        if (n > 0) {
          c.file_pos += static_cast<uint64_t>(n);
          c.body_sent += static_cast<uint64_t>(n);
        } else if (n == 0) {
          return close_conn(c);  // the file shrank under us: the length sent is a lie now
        }
      } else {
        return finish(c);
      }
      if (n > 0) {
        c.last_progress = Clock::now();
        continue;
      }
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        set_events(c, EPOLLOUT);
        return;
      }
      if (errno == EINTR) continue;
      return close_conn(c);
    }
  }

  // The response is out. The caller goes on with process() for what is buffered.
  void finish(Conn& c) {
    auto now = Clock::now();
    end_request(c, now);
    c.res.body.reset();
    c.res.file.reset();
    c.out.clear();
    if (c.res.close) {
      // Unread request bytes would make close() send a RST that can destroy the
      // response in flight (RFC 9112 §9.6): half-close, drain, then close.
      if (c.peer_closed) return close_conn(c);
      ::shutdown(c.fd, SHUT_WR);
      c.state = Conn::kLinger;
      c.deadline = now + std::chrono::milliseconds(kLingerMs);
      set_events(c, EPOLLIN | EPOLLRDHUP);
      return;
    }
    c.state = Conn::kRead;
    if (c.in.empty()) arm_idle(c, now);
  }

  // After a write finished outside process(): go on with buffered requests.
  void resume(uint64_t id) {
    auto it = conns.find(id);
    if (it != conns.end() && it->second->state == Conn::kRead) process(*it->second);
  }

  void end_request(Conn& c, Clock::time_point now) {
    if (!c.counted) return;
    c.counted = false;
    server.in_flight_.fetch_sub(1);
    if (server.observer_) {
      Exchange x{c.req, c.res.status, c.res.route, c.body_sent,
                 std::chrono::duration<double>(now - c.head_done).count()};
      server.observer_(x);
    }
  }

  void check_deadlines(Clock::time_point now) {
    std::vector<uint64_t> expired;
    auto send_timeout = std::chrono::milliseconds(server.options_.send_timeout_ms);
    for (auto& [id, c] : conns) {
      bool late = false;
      switch (c->state) {
        case Conn::kRead:
        case Conn::kLinger: late = now > c->deadline; break;
        case Conn::kWrite: late = now - c->last_progress > send_timeout; break;
        case Conn::kHandle: break;
      }
      if (late) expired.push_back(id);
    }
    for (auto id : expired) {
      Conn& c = *conns[id];
      if (c.state == Conn::kRead && !c.deadline_is_idle && !c.in.empty()) {
        // A request head that did not arrive in time: say so, then close.
        c.in.clear();
        c.req = Request{};
        c.req.remote_addr = c.remote;
        c.req.keep_alive = false;
        c.head_done = now;
        begin_request(c);
        c.state = Conn::kHandle;
        Response r = error_response(408, "request head not received within " +
                                             std::to_string(server.options_.header_timeout_ms) + " ms");
        r.close = true;
        start_write(c, std::move(r));
      } else {
        close_conn(c);
      }
    }
  }

  void close_conn(Conn& c) {
    if (c.counted) end_request(c, Clock::now());
    epoll_ctl(epoll_fd, EPOLL_CTL_DEL, c.fd, nullptr);
    ::close(c.fd);
    server.connections_.fetch_sub(1);
    conns.erase(c.id);  // destroys c
  }
};

HttpServer::HttpServer(CoreOptions options, Handler handler, Observer observer)
    : options_(std::move(options)), handler_(std::move(handler)), observer_(std::move(observer)) {}

HttpServer::~HttpServer() {
  loops_.clear();
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

int HttpServer::bind() {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  std::string port = std::to_string(options_.port);
  if (int rc = getaddrinfo(options_.host.c_str(), port.c_str(), &hints, &found); rc != 0) {
    error_ = gai_strerror(rc);
    return -1;
  }
  int fd = -1;
  for (addrinfo* a = found; a; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    // SO_REUSEADDR only: SO_REUSEPORT would let a second server bind a port in use
    // and silently share its connections.
    int yes = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, 4096) == 0) break;
    error_ = std::strerror(errno);
    ::close(fd);
    fd = -1;
  }
  freeaddrinfo(found);
  if (fd < 0) return -1;
  listen_fd_ = fd;
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  if (addr.ss_family == AF_INET6) return ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port);
  return ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
}

bool HttpServer::run() {
  if (listen_fd_ < 0) return false;
  // Every connection is a descriptor: take the hard limit.
  rlimit lim{};
  if (getrlimit(RLIMIT_NOFILE, &lim) == 0 && lim.rlim_cur < lim.rlim_max) {
    lim.rlim_cur = lim.rlim_max;
    setrlimit(RLIMIT_NOFILE, &lim);
  }
  int n = options_.io_threads > 0 ? options_.io_threads
                                  : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 0; i < n; ++i) {
    auto loop = std::make_unique<Loop>(*this);
    if (!loop->init()) {
      error_ = std::string("cannot create an event loop: ") + std::strerror(errno);
      loops_.clear();
      return false;
    }
    loops_.push_back(std::move(loop));
  }
  for (auto& l : loops_) {
    Loop* raw = l.get();
    l->thread = std::thread([raw] { raw->run(); });
  }
  for (auto& l : loops_) l->thread.join();
  loops_.clear();
  return true;
}

// The loops see the flag on their next tick (at most kTickMs later).
void HttpServer::stop() { stopping_.store(true); }

}  // namespace merian::server
