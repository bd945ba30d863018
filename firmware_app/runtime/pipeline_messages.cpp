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

}  // namespace deckloc::app
