#pragma once
// Camera-lidar extrinsic by maximising mutual information (paper §2.2, eq. 7):
// T^ = argmax_T MI(X, Y; T), T = [u, v, w, phi, theta, psi], from an initial guess, over one or
// several frames aggregated into one histogram.
//
// Parametrisation: x = [dt, dw] around the start T0, T(x) = [exp(dw) R0 | t0 + dt] - a translation
// and a rotation vector in the camera frame, so each search axis is one axis of the extrinsic the
// accuracy figures are stated on.
//
// Optimiser: coarse-to-fine compass search (pattern_search.hpp), one run per SearchLevel, each
// starting where the previous ended. See default_search_levels() in the .cpp for what was
// measured to choose it and its defaults.
#include <string>
#include <vector>

#include "estimation/calibration/calibration_frame.hpp"
#include "estimation/calibration/mutual_information_config.hpp"
#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::est::calib {

enum class CalibrationStatus {
  kConverged,       // every level's steps shrank to their final size
  kIterationLimit,  // some level stopped at max_iterations: the estimate may not be the maximum
  kTooFewPoints,    // fewer than min_projected_points project with the initial guess: refused
  kInvalidInput,    // no frames, bad intrinsics, or a non-gray image; `message` says which
};

const char* to_string(CalibrationStatus s);

struct MutualInformationResult {
  CalibrationStatus status = CalibrationStatus::kInvalidInput;
  std::string message;  // why, when refused
  Isometry3 T_camera_lidar = Isometry3::Identity();  // the initial guess when refused
  double initial_mutual_information = 0.0;  // at the guess, with the finest level's settings
  double mutual_information = 0.0;          // at the estimate, with the finest level's settings
  int points_used = 0;                      // projected at the estimate, over all frames
  int iterations = 0;                       // polls over all levels
  int evaluations = 0;                      // MI evaluations over all levels
  bool ok() const {
    return status == CalibrationStatus::kConverged || status == CalibrationStatus::kIterationLimit;
  }
};

// T(x) of the parametrisation above.
Isometry3 perturbed_extrinsic(const Isometry3& T0, const Eigen::Matrix<double, 6, 1>& x);

MutualInformationResult calibrate_by_mutual_information(const std::vector<CalibrationFrame>& frames,
                                                        const PinholeIntrinsics& intrinsics,
                                                        const Isometry3& initial_T_camera_lidar,
                                                        const MutualInformationConfig& config = {});

}  // namespace deckloc::est::calib
