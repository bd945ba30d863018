#pragma once
// An extrinsic estimate with its uncertainty, as each calibration method hands it to the fusion,
// and the 6-vector difference in the parametrisation every calibration file shares
// (perturbed_extrinsic(): x = [dt, dw], translation and rotation vector in the camera frame).
#include <Eigen/Core>

#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::est::calib {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

struct ExtrinsicEstimate {
  Isometry3 T_camera_lidar = Isometry3::Identity();
  Matrix6 covariance = Matrix6::Identity();  // of [dt, dw], m^2 and rad^2
  bool valid = false;
};

// x such that perturbed_extrinsic(T_ref, x) == T: [t - t_ref, log(R R_ref^T)].
Vector6 extrinsic_difference(const Isometry3& T, const Isometry3& T_ref);

}  // namespace deckloc::est::calib
