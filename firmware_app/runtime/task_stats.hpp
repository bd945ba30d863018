#pragma once
// Per-task timing counters: each activation records its wall and CPU run time and whether it
// overran its deadline. Percentiles come from a fixed log-spaced histogram so recording never
// allocates and costs a few nanoseconds.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "hal/time.hpp"

namespace deckloc::app {

struct TaskTimingSummary {
  std::string name;
  std::uint64_t activations = 0;
  std::uint64_t deadline_slips = 0;
  TimeNs deadline_ns = 0;
  double wall_mean_ms = 0, wall_p50_ms = 0, wall_p99_ms = 0, wall_max_ms = 0;
  double cpu_mean_ms = 0, cpu_total_s = 0;
};

class TaskStats {
 public:
  TaskStats(std::string name, TimeNs deadline_ns) : name_(std::move(name)), deadline_ns_(deadline_ns) {}

  const std::string& name() const { return name_; }
  TimeNs deadline_ns() const { return deadline_ns_; }

  // Called by the owning task only (single writer); readers see relaxed snapshots.
  // Returns true if this activation slipped its deadline.
  bool record(TimeNs wall_ns, TimeNs cpu_ns);

  TaskTimingSummary summary() const;

  // Histogram: bucket i covers [kMinNs * kGrowth^i, kMinNs * kGrowth^(i+1)).
  static constexpr int kBuckets = 96;
  static constexpr double kMinNs = 1000.0;  // 1 us; faster activations land in bucket 0
  static constexpr double kGrowth = 1.2;    // 20 % resolution up to ~ 1000 s
  static int bucket_of(TimeNs ns);
  static double bucket_upper_ns(int bucket);

 private:
  double percentile_ns(double q) const;

  std::string name_;
  TimeNs deadline_ns_;
  std::atomic<std::uint64_t> activations_{0}, slips_{0};
  std::atomic<std::int64_t> wall_total_ns_{0}, cpu_total_ns_{0}, wall_max_ns_{0};
  std::array<std::atomic<std::uint64_t>, kBuckets> histogram_{};
};

// CPU time consumed by the calling thread so far.
TimeNs thread_cpu_time_ns();
// The monotonic wall clock, independent of the loop's (possibly simulated) clock: run times are
// always real.
TimeNs wall_time_ns();

}  // namespace deckloc::app
