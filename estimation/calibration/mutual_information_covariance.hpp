#pragma once
// How well one MI estimate determines each degree of freedom, for the per-DoF fusion.
//
// N * MI (N projected points) is the log-likelihood ratio of the samples under the joint density
// against independent marginals, so -N d^2 MI / dx_i^2 at the maximum is an approximation of the
// Fisher information along axis i. It is measured by central differences along each axis of
// perturbed_extrinsic()'s parametrisation with the finest search level's settings. Off-diagonal
// terms are not measured (the covariance is diagonal). An axis along which MI is not curved down
// (flat, or not a maximum) carries no information: its variance is `unobserved_variance`.
// This is an approximation, and it measures how sharp the peak is, not whether the peak is at the
// truth: on a simulated deck frame (~250 points in view) it gave 1-1.6 cm and 0.05-0.12 degrees
// while the peak itself was 14 cm and 4 degrees from the true extrinsic. Fusion that trusts it
// must first have MI's maximum in the right place.
#include <vector>

#include "estimation/calibration/calibration_frame.hpp"
#include "estimation/calibration/extrinsic_estimate.hpp"
#include "estimation/calibration/mutual_information_config.hpp"

namespace deckloc::est::calib {

struct MutualInformationCovarianceConfig {
  double translation_step_m = 0.01;    // central-difference step per translation axis
  double rotation_step_rad = 0.002;    // per rotation axis
  double unobserved_translation_variance_m2 = 1.0;   // (1 m)^2
  double unobserved_rotation_variance_rad2 = 0.1;    // (~18 degrees)^2
};

// Diagonal covariance of [dt, dw] at `T_camera_lidar` (normally MI's estimate).
Matrix6 mutual_information_covariance(const std::vector<CalibrationFrame>& frames, const PinholeIntrinsics& intrinsics,
                                      const Isometry3& T_camera_lidar, const MutualInformationConfig& mi_config,
                                      const MutualInformationCovarianceConfig& config = {});

}  // namespace deckloc::est::calib
