#include "progress.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <memory>

namespace merian {

bool parse_progress_mode(const std::string& s, ProgressMode& out) {
  if (s == "auto") out = ProgressMode::automatic;
  else if (s == "terminal") out = ProgressMode::terminal;
  else if (s == "json") out = ProgressMode::json;
  else if (s == "none") out = ProgressMode::none;
  else return false;
  return true;
}

double eta_seconds(const ProgressEvent& e) {
  const bool by_buildings = e.buildings_total > 0 && std::string(e.stage) == "tiles";
  const double done = by_buildings ? static_cast<double>(e.buildings_done) : static_cast<double>(e.done);
  const double total = by_buildings ? static_cast<double>(e.buildings_total) : static_cast<double>(e.total);
  if (done >= total) return 0;
  if (done <= 0) return -1;
  return e.stage_elapsed_s * (total - done) / done;
}

std::string progress_json(const ProgressEvent& e) {
  const double eta = eta_seconds(e);
  // a tenth of a second is all a log reader needs; fewer digits keep lines short
  auto tenth = [](double s) { return std::round(s * 10) / 10; };
  nlohmann::json j = {{"stage", e.stage},
                      {"done", e.done},
                      {"total", e.total},
                      {"buildings_done", e.buildings_done},
                      {"buildings_total", e.buildings_total},
                      {"elapsed_s", tenth(e.elapsed_s)},
                      {"eta_s", eta < 0 ? nlohmann::json(nullptr) : nlohmann::json(tenth(eta))}};
  return j.dump();
}

Progress make_progress(ProgressMode mode, std::FILE* out) {
  if (mode == ProgressMode::automatic) mode = isatty(fileno(out)) ? ProgressMode::terminal : ProgressMode::none;
  if (mode == ProgressMode::none) return {};
  if (mode == ProgressMode::terminal)
    return [out](const ProgressEvent& e) {
      if (std::string(e.stage) == "read") {
        std::fprintf(out, "read   %zu buildings in %.0f s\n", e.buildings_total, e.elapsed_s);
        return;
      }
      const double eta = eta_seconds(e);
      std::fprintf(out, "\r%-6s %zu/%zu tiles, %zu/%zu buildings, %.0f s", e.stage, e.done, e.total, e.buildings_done,
                   e.buildings_total, e.elapsed_s);
      if (eta > 0) std::fprintf(out, ", about %.0f s left   ", eta);
      else std::fputs("                  ", out);
      if (e.done == e.total) std::fputc('\n', out);
      std::fflush(out);
    };
  struct Last {
    std::string stage;
    std::chrono::steady_clock::time_point at;
  };
  auto last = std::make_shared<Last>();
  return [out, last](const ProgressEvent& e) {
    const auto now = std::chrono::steady_clock::now();
    const bool first = last->stage != e.stage, final = e.done == e.total;
    if (!first && !final && now - last->at < std::chrono::seconds(1)) return;
    last->stage = e.stage, last->at = now;
    std::fprintf(out, "%s\n", progress_json(e).c_str());
    std::fflush(out);
  };
}

}  // namespace merian
