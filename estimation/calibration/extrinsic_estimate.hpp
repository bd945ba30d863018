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

// The camera's centre in the lidar frame, c = -R^T t, of X = T_camera_lidar.
Eigen::Vector3d camera_centre_in_lidar(const Isometry3& X);

// Covariance of [dt, dw] at X for a mount known to `position_sigma_m` in the camera's centre in
// the lidar frame, c = -R^T t, and to `rotation_sigma_rad` in its orientation, independently per
// axis. A turn of the camera by dw about its own centre moves t by dw x t = -[t]x dw, a move dc of
// its centre moves t by -R dc:  [dt; dw] = J [dc; dw],  J = [[-R, -[t]x], [0, I]]. A diagonal
// [dt, dw] covariance instead ties the centre to the lidar's origin: correcting a rotation drags
// the centre by the lever (the deck rig's 5.3 m: 9 cm per degree).
Matrix6 mount_covariance(const Isometry3& X, double position_sigma_m, double rotation_sigma_rad);

}  // namespace deckloc::est::calib
