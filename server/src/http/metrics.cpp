#include "http/metrics.h"

#include <cstdio>
#include <sstream>

namespace merian::server {

void Metrics::record(Route route, int status, double seconds) {
  int r = static_cast<int>(route);
  if (r < 0 || r >= kRoutes) r = static_cast<int>(Route::kOther);
  if (status < 100 || status >= kStatuses) status = 599;
  requests_[static_cast<size_t>(r * kStatuses + status)].fetch_add(1, std::memory_order_relaxed);
  size_t b = 0;
  while (b < kBuckets.size() && seconds > kBuckets[b]) ++b;
  buckets_[static_cast<size_t>(r) * (kBuckets.size() + 1) + b].fetch_add(1, std::memory_order_relaxed);
  sum_us_[static_cast<size_t>(r)].fetch_add(static_cast<uint64_t>(seconds * 1e6), std::memory_order_relaxed);
}

std::string Metrics::render(const std::vector<Sample>& extra) const {
  std::ostringstream s;
  s << "# HELP merian_http_requests_total HTTP requests answered, by route and status.\n"
       "# TYPE merian_http_requests_total counter\n";
  for (int r = 0; r < kRoutes; ++r)
    for (int st = 100; st < kStatuses; ++st)
      if (auto n = requests_[static_cast<size_t>(r * kStatuses + st)].load(std::memory_order_relaxed))
        s << "merian_http_requests_total{route=\"" << route_name(static_cast<Route>(r)) << "\",status=\"" << st
          << "\"} " << n << "\n";

  s << "# HELP merian_http_request_duration_seconds Time from the complete request head to the last byte written.\n"
       "# TYPE merian_http_request_duration_seconds histogram\n";
  for (int r = 0; r < kRoutes; ++r) {
    uint64_t cumulative = 0;
    std::ostringstream lines;
    const char* name = route_name(static_cast<Route>(r));
    for (size_t b = 0; b <= kBuckets.size(); ++b) {
      cumulative += buckets_[static_cast<size_t>(r) * (kBuckets.size() + 1) + b].load(std::memory_order_relaxed);
      lines << "merian_http_request_duration_seconds_bucket{route=\"" << name << "\",le=\"";
      if (b < kBuckets.size()) lines << kBuckets[b];
      else lines << "+Inf";
      lines << "\"} " << cumulative << "\n";
    }
    if (cumulative == 0) continue;
    char sum[64];
    std::snprintf(sum, sizeof sum, "%.6f", static_cast<double>(sum_us_[static_cast<size_t>(r)].load()) / 1e6);
    s << lines.str() << "merian_http_request_duration_seconds_sum{route=\"" << name << "\"} " << sum << "\n"
      << "merian_http_request_duration_seconds_count{route=\"" << name << "\"} " << cumulative << "\n";
  }
  for (auto& x : extra) {
    s << "# HELP " << x.name << " " << x.help << "\n# TYPE " << x.name << " " << x.type << "\n" << x.name << " ";
    char v[64];
    std::snprintf(v, sizeof v, "%.17g", x.value);
    s << v << "\n";
  }
  return s.str();
}

}  // namespace merian::server
