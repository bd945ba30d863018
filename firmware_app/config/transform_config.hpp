#pragma once
#include "firmware_app/config/config_types.hpp"
#include "hal/geometry_types.hpp"

namespace deckloc::app {

// The config's {xyz_m, rpy_deg} as a HAL pose (R = Rz(yaw) Ry(pitch) Rx(roll), degrees -> rad).
hal::Pose3 to_pose(const TransformConfig& t);

}  // namespace deckloc::app
