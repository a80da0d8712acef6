// Request counters and latency histograms for /metrics, in the Prometheus text
// exposition format (version 0.0.4). Lock-free: every I/O thread adds to relaxed
// atomics; the route set is fixed, so the series count is bounded.
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "http/message.h"

namespace merian::server {

class Metrics {
 public:
  static constexpr std::array<double, 13> kBuckets = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                      0.1,    0.25,  0.5,    1,     2.5,  10};
  void record(Route route, int status, double seconds);

  // Gauges and counters owned elsewhere, sampled when /metrics is asked for.
  struct Sample {
    std::string name, help, type;  // type: gauge or counter
    double value;
  };
  std::string render(const std::vector<Sample>& extra) const;

 private:
  static constexpr int kRoutes = static_cast<int>(Route::kCount);
  static constexpr int kStatuses = 600;
  std::array<std::atomic<uint64_t>, kRoutes * kStatuses> requests_{};
  std::array<std::atomic<uint64_t>, kRoutes*(kBuckets.size() + 1)> buckets_{};
  std::array<std::atomic<uint64_t>, kRoutes> sum_us_{};
};

}  // namespace merian::server
