#pragma once
// Which degrees of freedom of X = T_camera_lidar a set of motion pairs observes.
//
// The refinement's residuals, linearised at X with X' = [exp(dw) R_X | t_X + dt] (dw, dt in the
// camera frame, as perturbed_extrinsic()):
//   rotation (eq. 1's rotation part, R_A R_X = R_X R_B, as log R_A = R_X log R_B = alpha):
//     r_R = R_X beta - alpha,                      d r_R / d dw = -[R_X beta]x,   d r_R / d dt = 0
//   translation (R_A t_X + t_A = R_X t_B + t_X):
//     r_t = (R_A - I) t_X - R_X t_B + t_A,          d r_t / d dw = [R_X t_B]x,    d r_t / d dt = R_A - I
// Stacked over the pairs and whitened by the odometry noise, J^T J is the information about X.
// Its rotation block's singular directions are the rotation system's, the Schur complement on
// translation the translation system's: all rotations about one axis (planar taxiing) leave
// (R_A - I) without that axis, so translation along the yaw axis is unobserved; yaw-only
// rotations leave the rotation about it observed only through t_A = R_X t_B.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/calibration/hand_eye_config.hpp"
#include "estimation/calibration/motion_pair.hpp"

namespace deckloc::est::calib {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

struct ObservedDirection {
  Eigen::Vector3d axis_camera = Eigen::Vector3d::Zero();  // unit, camera optical frame
  Eigen::Vector3d axis_lidar = Eigen::Vector3d::Zero();   // the same direction in the lidar frame
  double singular_value = 0.0;  // of the whitened stacked system (sqrt of the information)
  double std_dev = 0.0;         // 1 / singular_value: rad for rotation, m for translation
  bool weak = false;            // std_dev above the config's weak_*_std
};

struct HandEyeObservability {
  // Sorted from the best to the least observed.
  std::array<ObservedDirection, 3> rotation, translation;
  bool any_weak() const;
  // "translation weak along lidar z (up) [0.00 0.02 1.00]: 12 cm" style, one clause per weak
  // direction; "all observed" when none is.
  std::string describe() const;
};

// Whitened information J^T J of the pairs at X (above), each pair weighted by `weights` (the
// robust loss's, 1 when empty).
Matrix6 hand_eye_information(const std::vector<MotionPair>& pairs, const Isometry3& X,
                             const std::vector<double>& weights, const HandEyeConfig& config);

// The report from an information matrix (prior excluded).
HandEyeObservability hand_eye_observability(const Matrix6& information, const Isometry3& X,
                                            const HandEyeConfig& config);

// "lidar x (forward)"-style name of the lidar axis a direction is nearest to.
std::string lidar_axis_name(const Eigen::Vector3d& axis_lidar);

}  // namespace deckloc::est::calib
