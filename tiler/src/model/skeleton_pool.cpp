// Skeleton worker processes (see skeleton_pool.h). Each worker is forked
// from the tiler and talks over a Unix socketpair (send with MSG_NOSIGNAL, so
// a dead worker cannot raise SIGPIPE in the tiler). A request is one polygon;
// the answer comes within `skeleton_timeout_ms` or the worker is killed
// (SIGKILL) and replaced. The work itself is bounded by counts
// (skeleton.h: vertices, reflex × vertices, CGAL events), which give the same
// answer on any machine; the clock is only the last guard against a hang,
// set far above the slowest call under those bounds (merian-skeleton-bench),
// and a run it stops says so (report.json `load_dependent`).
//
// fork() in a multi-threaded process: the child only runs compute_skeleton
// and socket I/O on its own copy of memory, and glibc keeps malloc usable in
// a forked child; it never returns into the tiler (it _exits).
#include "skeleton_pool.h"

#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>

namespace merian {
namespace {

// ---- byte encoding
struct Writer {
  std::vector<uint8_t>& out;
  template <class T>
  void put(T v) {
    const auto* b = reinterpret_cast<const uint8_t*>(&v);
    out.insert(out.end(), b, b + sizeof(T));
  }
};
struct Reader {
  const uint8_t* p;
  std::size_t n;
  bool ok = true;
  template <class T>
  T get() {
    T v{};
    if (n < sizeof(T)) { ok = false; return v; }
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T), n -= sizeof(T);
    return v;
  }
};

bool write_all(int fd, const uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t k = send(fd, p, n, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    p += k, n -= static_cast<std::size_t>(k);
  }
  return true;
}

// Reads exactly n bytes before the deadline (deadline_ms < 0: no bound).
// Returns 1 done, 0 EOF/error, -1 timeout.
int read_all(int fd, uint8_t* p, std::size_t n, std::chrono::steady_clock::time_point deadline, bool bounded) {
  while (n > 0) {
    if (bounded) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
      if (left <= 0) return -1;
      pollfd pf{fd, POLLIN, 0};
      const int r = poll(&pf, 1, static_cast<int>(left));
      if (r < 0 && errno == EINTR) continue;
      if (r == 0) return -1;
      if (r < 0) return 0;
    }
    const ssize_t k = read(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return 0;
    p += k, n -= static_cast<std::size_t>(k);
  }
  return 1;
}

bool send_message(int fd, const std::vector<uint8_t>& m) {
  const uint32_t len = static_cast<uint32_t>(m.size());
  return write_all(fd, reinterpret_cast<const uint8_t*>(&len), 4) && write_all(fd, m.data(), m.size());
}

int recv_message(int fd, std::vector<uint8_t>& m, std::chrono::steady_clock::time_point deadline, bool bounded) {
  uint32_t len = 0;
  int r = read_all(fd, reinterpret_cast<uint8_t*>(&len), 4, deadline, bounded);
  if (r != 1) return r;
  if (len > (1u << 30)) return 0;
  m.resize(len);
  return read_all(fd, m.data(), len, deadline, bounded);
}

// ---- the worker's side
[[noreturn]] void worker_main(int fd) {
  signal(SIGINT, SIG_IGN);  // the tiler decides when workers end (EOF on the socket)
  std::vector<uint8_t> req, rep;
  for (;;) {
    if (recv_message(fd, req, {}, false) != 1) _exit(0);
    if (req.empty()) _exit(0);
    const uint8_t fault = req[0];
    if (fault == 1) for (;;) pause();  // test hook: a hang
    if (fault == 2) raise(SIGSEGV);    // test hook: a crash
    Polygon p;
    Skeleton s;
    std::string why;
    rep.clear();
    if (!decode_polygon(req.data() + 1, req.size() - 1, p)) {
      rep.push_back(0);
      why = "bad request";
    } else if (const SkeletonStatus st = compute_skeleton(p, s, why); st == SkeletonStatus::ok) {
      rep.push_back(1);
      encode_skeleton(s, rep);
    } else {
      rep.push_back(st == SkeletonStatus::bounded ? 2 : 0);
    }
    if (rep[0] != 1) rep.insert(rep.end(), why.begin(), why.end());
    if (!send_message(fd, rep)) _exit(0);
  }
}

struct Worker {
  pid_t pid = -1;
  int fd = -1;
  bool busy = false;
  bool started = false;  // spawned once already: the next spawn is a restart
};

class Pool {
 public:
  ~Pool() {
    std::lock_guard lock(mu_);
    for (auto& w : workers_) stop(w, false);
  }
  SkeletonStatus call(const Polygon& p, const RoofOptions& opt, Skeleton& out, std::string& why) {
    std::size_t slot;
    {
      std::unique_lock lock(mu_);
      if (workers_.size() < static_cast<std::size_t>(opt.skeleton_workers)) workers_.resize(opt.skeleton_workers);
      cv_.wait(lock, [&] {
        for (auto& w : workers_)
          if (!w.busy) return true;
        return false;
      });
      slot = 0;
      while (workers_[slot].busy) ++slot;
      workers_[slot].busy = true;
      ++stats_.calls;
      if (workers_[slot].pid < 0 && !spawn(workers_[slot])) {
        workers_[slot].busy = false;
        cv_.notify_one();
        why = "cannot start a skeleton worker";
        return SkeletonStatus::failed;
      }
    }
    Worker& w = workers_[slot];  // ours while busy
    std::vector<uint8_t> req{static_cast<uint8_t>(opt.skeleton_fault == "hang" ? 1 : opt.skeleton_fault == "crash" ? 2 : 0)};
    encode_polygon(p, req);
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::microseconds(static_cast<long>(opt.skeleton_timeout_ms * 1000));
    std::vector<uint8_t> rep;
    int r = send_message(w.fd, req) ? recv_message(w.fd, rep, deadline, true) : 0;
    SkeletonStatus st;
    if (r == 1 && !rep.empty() && rep[0] == 1 && decode_skeleton(rep.data() + 1, rep.size() - 1, out)) {
      st = SkeletonStatus::ok;
    } else if (r == 1 && !rep.empty() && (rep[0] == 0 || rep[0] == 2)) {
      why.assign(rep.begin() + 1, rep.end());
      st = rep[0] == 2 ? SkeletonStatus::bounded : SkeletonStatus::failed;
    } else {
      st = r == -1 ? SkeletonStatus::timeout : SkeletonStatus::crashed;
      why = r == -1 ? "skeleton timed out" : "skeleton worker died";
    }
    std::lock_guard lock(mu_);
    if (st == SkeletonStatus::timeout || st == SkeletonStatus::crashed) {
      stop(w, true);
      ++(st == SkeletonStatus::timeout ? stats_.timeouts : stats_.crashes);
    }
    w.busy = false;
    cv_.notify_one();
    return st;
  }
  SkeletonPoolStats stats() {
    std::lock_guard lock(mu_);
    return stats_;
  }

 private:
  bool spawn(Worker& w) {
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) return false;
    const pid_t pid = fork();
    if (pid < 0) {
      close(sv[0]), close(sv[1]);
      return false;
    }
    if (pid == 0) {
      close(sv[0]);
      for (auto& o : workers_)
        if (o.fd >= 0) close(o.fd);
      worker_main(sv[1]);
    }
    close(sv[1]);
    w.pid = pid, w.fd = sv[0];
    if (w.started) ++stats_.restarts;
    w.started = true;
    return true;
  }
  void stop(Worker& w, bool kill_it) {
    if (w.pid < 0) return;
    if (kill_it) kill(w.pid, SIGKILL);
    close(w.fd);
    int status;
    waitpid(w.pid, &status, 0);
    w.pid = -1, w.fd = -1;
  }
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Worker> workers_;  // a deque: growing it keeps references to busy workers valid
  SkeletonPoolStats stats_;
};

Pool& pool() {
  static Pool p;
  return p;
}

}  // namespace

void encode_polygon(const Polygon& p, std::vector<uint8_t>& out) {
  Writer w{out};
  w.put<uint32_t>(static_cast<uint32_t>(1 + p.holes.size()));
  auto ring = [&](const Ring& r) {
    w.put<uint32_t>(static_cast<uint32_t>(r.size()));
    for (const auto& v : r) w.put(v.x), w.put(v.y);
  };
  ring(p.outer);
  for (const auto& h : p.holes) ring(h);
}

bool decode_polygon(const uint8_t* data, std::size_t n, Polygon& p) {
  Reader r{data, n};
  const uint32_t rings = r.get<uint32_t>();
  if (!r.ok || rings == 0 || rings > n) return false;
  p = {};
  for (uint32_t k = 0; k < rings && r.ok; ++k) {
    Ring ring(r.get<uint32_t>());
    if (ring.size() > n) return false;
    for (auto& v : ring) v.x = r.get<double>(), v.y = r.get<double>();
    if (k == 0) p.outer = std::move(ring);
    else p.holes.push_back(std::move(ring));
  }
  return r.ok && r.n == 0;
}

void encode_skeleton(const Skeleton& s, std::vector<uint8_t>& out) {
  Writer w{out};
  w.put<uint32_t>(static_cast<uint32_t>(s.nodes.size()));
  for (const auto& nd : s.nodes) w.put(nd.x), w.put(nd.y), w.put(nd.time), w.put(nd.ring), w.put(nd.index);
  w.put<uint32_t>(static_cast<uint32_t>(s.faces.size()));
  for (const auto& f : s.faces) {
    w.put(f.ring), w.put(f.edge), w.put<uint32_t>(static_cast<uint32_t>(f.nodes.size()));
    for (uint32_t i : f.nodes) w.put(i);
  }
}

bool decode_skeleton(const uint8_t* data, std::size_t n, Skeleton& s) {
  Reader r{data, n};
  s = {};
  const uint32_t nn = r.get<uint32_t>();
  if (!r.ok || nn > n) return false;
  s.nodes.resize(nn);
  for (auto& nd : s.nodes) nd.x = r.get<double>(), nd.y = r.get<double>(), nd.time = r.get<double>(), nd.ring = r.get<int32_t>(), nd.index = r.get<int32_t>();
  const uint32_t nf = r.get<uint32_t>();
  if (!r.ok || nf > n) return false;
  s.faces.resize(nf);
  for (auto& f : s.faces) {
    f.ring = r.get<int32_t>(), f.edge = r.get<int32_t>();
    const uint32_t k = r.get<uint32_t>();
    if (!r.ok || k > n) return false;
    f.nodes.resize(k);
    for (auto& i : f.nodes) i = r.get<uint32_t>();
  }
  return r.ok && r.n == 0;
}

SkeletonStatus skeleton_call(const Polygon& local, const RoofOptions& opt, Skeleton& out, std::string& why) {
  if (opt.skeleton_workers <= 0) return compute_skeleton(local, out, why);
  return pool().call(local, opt, out, why);
}

SkeletonPoolStats skeleton_pool_stats() { return pool().stats(); }

}  // namespace merian
