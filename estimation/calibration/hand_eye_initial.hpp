#pragma once
// The linear initial estimate of X for hand-eye calibration, by OpenCV's cv::calibrateHandEye.
#include <optional>
#include <vector>

#include "estimation/calibration/hand_eye_config.hpp"
#include "estimation/calibration/motion_pair.hpp"

namespace deckloc::est::calib {

// nullopt when fewer than two pairs rotate by config.min_initial_rotation_rad or OpenCV fails.
std::optional<Isometry3> initial_hand_eye(const std::vector<MotionPair>& pairs, const HandEyeConfig& config);

}  // namespace deckloc::est::calib
