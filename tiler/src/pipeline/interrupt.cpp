#include "interrupt.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <thread>

#include "merian/exit_codes.h"

namespace merian {

std::mutex& interrupt_mutex() {
  static std::mutex m;
  return m;
}

std::string& interrupt_staging() {
  static std::string dir;
  return dir;
}

std::string& interrupt_published() {
  static std::string dir;
  return dir;
}

void install_interrupt_handler() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set] {
    int sig = 0;
    while (sigwait(&set, &sig) != 0) {
    }
    // the lock is never released: the process ends holding it, so no
    // commit can start after the clean-up
    interrupt_mutex().lock();
    const std::string dir = interrupt_staging(), published = interrupt_published();
    std::error_code ec;
    if (!dir.empty()) std::filesystem::remove_all(dir, ec);
    const char* name = sig == SIGTERM ? "SIGTERM" : "SIGINT";
    if (!published.empty()) {
      std::fprintf(stderr, "merian-tiler: %s after the new output was in place: %s is complete%s%s\n", name,
                   published.c_str(), dir.empty() ? "" : ", removed the previous output ", dir.c_str());
      std::fflush(stderr);
      _exit(kExitOk);
    }
    std::fprintf(stderr, "merian-tiler: %s: stopped%s%s\n", name, dir.empty() ? "" : ", removed ", dir.c_str());
    std::fflush(stderr);
    _exit(kExitInterrupted);
  }).detach();
}

}  // namespace merian
