#pragma once
// Hand-eye calibration of X = T_camera_lidar from time-aligned relative motions of the two
// odometries (paper §2.1, eq. 1: A X = X B; motion_pair.hpp derives it).
//
// 1. Initial estimate: OpenCV's cv::calibrateHandEye (Park-Martin by default) - see
//    hand_eye_initial.cpp for how relative motions are mapped onto its absolute-pose form. The
//    refinement starts from it, or from the prior when the robust cost is lower there.
// 2. Refinement: Ceres over every pair, X's rotation on the quaternion manifold; each pair's
//    whitened residual (rotation and translation parts of AX = XB) under a Cauchy loss so a bad
//    pair (odometry failure, misalignment) is down-weighted; a wide prior at the caller's current
//    extrinsic holds the directions the motions do not observe.
// 3. Observability (hand_eye_observability.hpp) and covariance at the solution.
#include <string>
#include <vector>

#include "estimation/calibration/hand_eye_config.hpp"
#include "estimation/calibration/hand_eye_observability.hpp"
#include "estimation/calibration/motion_pair.hpp"

namespace deckloc::est::calib {

enum class HandEyeStatus {
  kOk,
  kTooFewPairs,    // fewer than config.min_pairs
  kInvalidInput,   // a non-finite motion; `message` says which pair
  kSolverFailed,   // Ceres found no usable solution; `message` has its report
};

const char* to_string(HandEyeStatus s);

struct HandEyeResult {
  HandEyeStatus status = HandEyeStatus::kInvalidInput;
  std::string message;
  Isometry3 T_camera_lidar = Isometry3::Identity();  // the prior when not ok
  Isometry3 initial_T_camera_lidar = Isometry3::Identity();  // OpenCV's, or the prior if it had none
  bool initial_from_opencv = false;
  // Covariance of [dt, dw] (perturbed_extrinsic's parametrisation, camera frame) at the
  // solution: robust-weighted motion information plus the prior.
  Matrix6 covariance = Matrix6::Identity();
  Matrix6 information = Matrix6::Zero();  // of the motions alone, robust-weighted
  HandEyeObservability observability;
  std::vector<double> pair_weights;  // the Cauchy loss's weight rho'(s) of each pair, 0..1
  int outliers = 0;                  // pairs with weight < 0.1 (residual beyond 3 loss scales)
  double rms_rotation_residual_rad = 0.0;     // over the inliers
  double rms_translation_residual_m = 0.0;    // over the inliers
  int iterations = 0;
  bool ok() const { return status == HandEyeStatus::kOk; }
};

HandEyeResult calibrate_hand_eye(const std::vector<MotionPair>& pairs, const Isometry3& prior_T_camera_lidar,
                                 const HandEyeConfig& config = {});

// The refinement's cost of pairs [begin, end) at X without the prior: the sum of each pair's
// Cauchy-robustified squared whitened residual (in sigma^2).
double hand_eye_cost(std::vector<MotionPair>::const_iterator begin, std::vector<MotionPair>::const_iterator end,
                     const Isometry3& T_camera_lidar, const HandEyeConfig& config);

}  // namespace deckloc::est::calib
