#pragma once
// What the fusion task decided over a run, for metrics.json, the run's printed summary and
// report.html: the estimator's counters and, for each sensor, at how many nodes each verdict was
// given (used, left out and why, recovering). Written by the fusion task when it ends; read after
// its thread was joined.
#include <array>
#include <cstddef>
#include <cstdint>

#include "estimation/fusion/fusion_types.hpp"

namespace deckloc::app {

inline constexpr std::size_t kFusionSensorCount = static_cast<std::size_t>(est::fusion::kSensorCount);

struct FusionRunSummary {
  bool ran = false;  // fusion was enabled and its task ended (not by an error)
  est::fusion::FusionCounters counters;
  // Nodes by sensor (est::fusion::Sensor) and verdict (est::fusion::SensorVerdict).
  std::array<std::array<std::uint64_t, est::fusion::kSensorVerdictCount>, kFusionSensorCount> verdict_nodes{};
  // Nodes at which the sensor was not in the graph (admitted false after the interval).
  std::array<std::uint64_t, kFusionSensorCount> excluded_nodes{};
};

// A short key for verdict `v` (an est::fusion::SensorVerdict's value), e.g. "gyro_disagreement";
// "?" out of range.
const char* fusion_verdict_key(std::size_t v);
const char* fusion_sensor_key(std::size_t s);

}  // namespace deckloc::app
