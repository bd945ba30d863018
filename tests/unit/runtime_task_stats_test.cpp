#include <gtest/gtest.h>

#include "firmware_app/runtime/task_stats.hpp"

namespace deckloc::app {
namespace {

TEST(RuntimeTaskStats, CountsSlipsAgainstTheDeadline) {
  TaskStats s("t", 10 * kNsPerMillisecond);
  EXPECT_FALSE(s.record(5 * kNsPerMillisecond, 4 * kNsPerMillisecond));
  EXPECT_TRUE(s.record(11 * kNsPerMillisecond, 1 * kNsPerMillisecond));
  EXPECT_FALSE(s.record(10 * kNsPerMillisecond, 1 * kNsPerMillisecond));  // on time exactly
  const TaskTimingSummary sum = s.summary();
  EXPECT_EQ(sum.activations, 3u);
  EXPECT_EQ(sum.deadline_slips, 1u);
  EXPECT_NEAR(sum.wall_mean_ms, 26.0 / 3.0, 1e-9);
  EXPECT_NEAR(sum.cpu_mean_ms, 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(sum.wall_max_ms, 11.0);
}

TEST(RuntimeTaskStats, PercentilesAreNeverOptimistic) {
  TaskStats s("t", 0);
  for (int i = 1; i <= 100; ++i) s.record(i * kNsPerMillisecond, 0);
  const TaskTimingSummary sum = s.summary();
  // Histogram resolution is 20 %: the reported value is at or above the true one, within it.
  EXPECT_GE(sum.wall_p50_ms, 50.0);
  EXPECT_LE(sum.wall_p50_ms, 50.0 * TaskStats::kGrowth);
  EXPECT_GE(sum.wall_p99_ms, 99.0);
  EXPECT_LE(sum.wall_p99_ms, 100.0);  // capped by the true maximum
  EXPECT_EQ(sum.deadline_slips, 0u);   // no deadline configured
}

TEST(RuntimeTaskStats, EmptyStatsAreZero) {
  const TaskTimingSummary sum = TaskStats("t", 0).summary();
  EXPECT_EQ(sum.activations, 0u);
  EXPECT_EQ(sum.wall_p99_ms, 0.0);
}

}  // namespace
}  // namespace deckloc::app
