#include "firmware_app/runtime/task_stats.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>

namespace deckloc::app {

int TaskStats::bucket_of(TimeNs ns) {
  if (ns <= static_cast<TimeNs>(kMinNs)) return 0;
  const int b = static_cast<int>(std::log(static_cast<double>(ns) / kMinNs) / std::log(kGrowth));
  return std::clamp(b, 0, kBuckets - 1);
}

double TaskStats::bucket_upper_ns(int bucket) { return kMinNs * std::pow(kGrowth, bucket + 1); }

bool TaskStats::record(TimeNs wall_ns, TimeNs cpu_ns) {
  activations_.fetch_add(1, std::memory_order_relaxed);
  wall_total_ns_.fetch_add(wall_ns, std::memory_order_relaxed);
  cpu_total_ns_.fetch_add(cpu_ns, std::memory_order_relaxed);
  if (wall_ns > wall_max_ns_.load(std::memory_order_relaxed)) {
    wall_max_ns_.store(wall_ns, std::memory_order_relaxed);
  }
  histogram_[bucket_of(wall_ns)].fetch_add(1, std::memory_order_relaxed);
  const bool slipped = deadline_ns_ > 0 && wall_ns > deadline_ns_;
  if (slipped) slips_.fetch_add(1, std::memory_order_relaxed);
  return slipped;
}

double TaskStats::percentile_ns(double q) const {
  const std::uint64_t n = activations_.load(std::memory_order_relaxed);
  if (n == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n)));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += histogram_[b].load(std::memory_order_relaxed);
    // Report the bucket's upper edge, capped by the true maximum: never optimistic.
    if (seen >= rank) {
      return std::min(bucket_upper_ns(b), static_cast<double>(wall_max_ns_.load()));
    }
  }
  return static_cast<double>(wall_max_ns_.load());
}

TaskTimingSummary TaskStats::summary() const {
  TaskTimingSummary s;
  s.name = name_;
  s.activations = activations_.load(std::memory_order_relaxed);
  s.deadline_slips = slips_.load(std::memory_order_relaxed);
  s.deadline_ns = deadline_ns_;
  constexpr double kNsPerMs = 1e6;
  if (s.activations > 0) {
    const auto n = static_cast<double>(s.activations);
    s.wall_mean_ms = static_cast<double>(wall_total_ns_.load()) / n / kNsPerMs;
    s.cpu_mean_ms = static_cast<double>(cpu_total_ns_.load()) / n / kNsPerMs;
    s.wall_p50_ms = percentile_ns(0.50) / kNsPerMs;
    s.wall_p99_ms = percentile_ns(0.99) / kNsPerMs;
    s.wall_max_ms = static_cast<double>(wall_max_ns_.load()) / kNsPerMs;
  }
  s.cpu_total_s = to_seconds(cpu_total_ns_.load());
  return s;
}

TimeNs thread_cpu_time_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

TimeNs wall_time_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}

}  // namespace deckloc::app
