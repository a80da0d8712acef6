// merian-server: serves tilesets, the web client, styles and OSMesa thumbnails.
// Options: server/src/http/options.cpp; exit codes: merian/exit_codes.h; URLs: docs/server.md.
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#include <pthread.h>

#include "merian/exit_codes.h"
#include "http/options.h"
#include "http/server.h"

namespace fs = std::filesystem;
using namespace merian;
using namespace merian::server;

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) exe = fs::absolute(argv[0]);

  ExitCode code = kExitArgs;
  auto parsed = parse_options(args, exe, fs::current_path(), &code);
  if (!parsed.ok()) {
    for (auto& e : parsed.errors) std::cerr << "merian-server: " << e << "\n";
    return code;
  }
  const ServerOptions& options = *parsed.value;
  if (options.help) {
    std::cout << usage_text();
    return kExitOk;
  }
  if (options.version) {
    std::cout << "merian-server " << MERIAN_VERSION << "\n";
    return kExitOk;
  }

  // SIGINT/SIGTERM go to one thread that stops the server: block them everywhere
  // before the worker threads exist, then wait for them there.
  std::signal(SIGPIPE, SIG_IGN);
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  code = kExitPaths;
  auto created = App::create(options, &code);
  for (auto& w : created.warnings) std::cerr << "merian-server: warning: " << w << "\n";
  if (!created.ok()) {
    for (auto& e : created.errors) std::cerr << "merian-server: " << e << "\n";
    return code;
  }
  App& app = **created.value;

  int port = app.bind();
  if (port < 0) {
    std::cerr << "merian-server: cannot listen on " << options.host << ":" << options.port << "\n";
    return kExitListen;
  }
  // After a stop signal the library waits for idle keep-alive connections to time
  // out (up to 5 s) before listen() returns: let the requests in flight finish (at
  // most 10 s), then leave without that wait.
  std::mutex done_mutex;
  std::condition_variable done_cv;
  bool done = false;
  std::thread signal_thread([&] {
    int sig = 0;
    sigwait(&stop_signals, &sig);
    app.stop();
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    std::unique_lock lock(done_mutex);
    while (!done) {
      if (app.in_flight() == 0 || std::chrono::steady_clock::now() > deadline) {
        std::cout.flush();
        std::_Exit(kExitOk);
      }
      done_cv.wait_for(lock, std::chrono::milliseconds(20));
    }
  });
  // Tests and scripts wait for exactly this line.
  std::cout << "merian-server listening on http://" << options.host << ":" << port << std::endl;
  bool ok = app.listen();
  {
    std::lock_guard lock(done_mutex);
    done = true;
  }
  done_cv.notify_all();
  // listen() returned without a signal (an error): wake the signal thread.
  pthread_kill(signal_thread.native_handle(), SIGTERM);
  signal_thread.join();
  return ok ? kExitOk : kExitListen;
}
