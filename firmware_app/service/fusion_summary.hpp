#pragma once
// What the fusion task decided over a run, for metrics.json and the run's printed summary: the
// estimator's counters and, for each sensor, at how many nodes each verdict was given (used,
// left out and why, recovering). Written by the fusion task when it ends; read after its thread
// was joined.
#include <array>
#include <cstddef>
#include <cstdint>

namespace deckloc::app {

// est::fusion::SensorVerdict's enumerators, in order (checked where the counts are taken).
inline constexpr std::size_t kFusionVerdictCount = 10;
inline constexpr std::size_t kFusionSensorCount = 2;  // camera, lidar (est::fusion::Sensor)

struct FusionRunSummary {
  bool ran = false;  // fusion was enabled and its task ended (not by an error)
  std::uint64_t nodes = 0;
  std::uint64_t coasted_nodes = 0;
  std::uint64_t factors_outside_window = 0;
  std::uint64_t visual_spans_rejected = 0;
  std::uint64_t pending_overflow = 0;
  std::uint64_t solves_not_converged = 0;
  std::uint64_t restarts = 0;
  std::uint64_t camera_mount_steps = 0;
  std::uint64_t camera_mount_steps_undone = 0;
  std::uint64_t gyro_factors = 0;
  std::uint64_t gyro_intervals_uncovered = 0;
  // Nodes by sensor (camera, lidar) and verdict (est::fusion::SensorVerdict).
  std::array<std::array<std::uint64_t, kFusionVerdictCount>, kFusionSensorCount> verdict_nodes{};
  // Nodes at which the sensor was not in the graph (admitted false after the interval).
  std::array<std::uint64_t, kFusionSensorCount> excluded_nodes{};
};

// A short key for verdict `v` (an est::fusion::SensorVerdict's value), e.g. "gyro_disagreement";
// "?" out of range.
const char* fusion_verdict_key(std::size_t v);
const char* fusion_sensor_key(std::size_t s);

}  // namespace deckloc::app
