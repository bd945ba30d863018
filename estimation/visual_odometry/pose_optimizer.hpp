#pragma once
// Motion-only optimisation (eq. 10): the camera pose that minimises the robust (Huber) sum of
// the stereo reprojection errors of eq. 11 over the 2D-3D correspondences, in Ceres on the SE(3)
// manifold. Outliers are removed by the chi-square test (3 DoF stereo 7.815, 2 DoF left-only
// 5.991) in rounds with re-optimisation of the inliers (as ORB-SLAM2's PoseOptimization), so a
// feature whose motion disagrees with the rest (a wave on the sea, a moving tractor) is rejected
// rather than dragging the pose. The covariance is the inverse of J^T J of the inliers at the
// solution, in the right-perturbation tangent space [rotation, translation] of se3_manifold.hpp.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimation/visual_odometry/stereo_camera.hpp"

namespace deckloc::est::vo {

struct PoseObservation {
  Eigen::Vector3d point_w;   // the landmark in the world frame
  double u = 0, v = 0;       // left pixel
  double u_right = -1.0;     // right column; < 0: left-only observation
  double sigma_px = 1.0;     // level scale of the keypoint
};

struct PoseOptimizerConfig {
  int rounds = 4;               // chi-square classification rounds (ORB-SLAM2: 4)
  int iterations_per_round = 10;
  int robust_rounds = 2;        // Huber kernel in the first rounds, plain least squares after
};

struct PoseEstimate {
  Eigen::Isometry3d T_w_c = Eigen::Isometry3d::Identity();
  std::vector<bool> inlier;     // per observation
  int inliers = 0;
  double inlier_rms_px = 0.0;   // RMS of the whitened inlier residual norms per observation row
  // 6x6 covariance of the right perturbation [δθ (rad), δt (m)] of T_w_c; zero when it could not
  // be computed (fewer than 3 inliers or a singular J^T J).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  bool converged = false;
};

// Starts from T_w_c_guess (the constant-velocity prediction).
PoseEstimate optimize_pose(const StereoIntrinsics& K, const std::vector<PoseObservation>& observations,
                           const Eigen::Isometry3d& T_w_c_guess, const PoseOptimizerConfig& config = {});

}  // namespace deckloc::est::vo
