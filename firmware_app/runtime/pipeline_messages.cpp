#include "firmware_app/runtime/pipeline_messages.hpp"

namespace deckloc::app {

const char* to_string(SensorId s) {
  switch (s) {
    case SensorId::kCamera: return "camera";
    case SensorId::kLidar: return "lidar";
    case SensorId::kImu: return "imu";
    case SensorId::kGroundTruth: return "ground_truth";
  }
  return "?";
}

const char* to_string(SensorState s) {
  switch (s) {
    case SensorState::kOk: return "ok";
    case SensorState::kError: return "error";
    case SensorState::kEnded: return "ended";
  }
  return "?";
}

const char* to_string(EstimatorId e) {
  switch (e) {
    case EstimatorId::kVisualOdometry: return "visual_odometry";
    case EstimatorId::kLidarOdometry: return "lidar_odometry";
  }
  return "?";
}

const char* to_string(EstimatorState s) {
  switch (s) {
    case EstimatorState::kOk: return "ok";
    case EstimatorState::kWeak: return "weak";
    case EstimatorState::kDegenerate: return "degenerate";
    case EstimatorState::kLost: return "lost";
    case EstimatorState::kPaused: return "paused";
  }
  return "?";
}

const char* to_string(FusionState s) {
  switch (s) {
    case FusionState::kOk: return "ok";
    case FusionState::kSensorExcluded: return "sensor_excluded";
    case FusionState::kCoasting: return "coasting";
    case FusionState::kPaused: return "paused";
  }
  return "?";
}

const char* to_string(CalibrationStatus s) {
  switch (s) {
    case CalibrationStatus::kConverging: return "converging";
    case CalibrationStatus::kConverged: return "converged";
    case CalibrationStatus::kTrackingChange: return "tracking_change";
    case CalibrationStatus::kUnobservableAxes: return "unobservable_axes";
  }
  return "?";
}

}  // namespace deckloc::app
