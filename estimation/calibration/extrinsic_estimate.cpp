#include "estimation/calibration/extrinsic_estimate.hpp"

namespace deckloc::est::calib {

Vector6 extrinsic_difference(const Isometry3& T, const Isometry3& T_ref) {
  Vector6 x;
  x.head<3>() = T.translation() - T_ref.translation();
  const Eigen::AngleAxisd aa(T.linear() * T_ref.linear().transpose());
  x.tail<3>() = aa.angle() * aa.axis();
  return x;
}

Eigen::Vector3d camera_centre_in_lidar(const Isometry3& X) {
  return -X.linear().transpose() * X.translation();
}

Matrix6 mount_covariance(const Isometry3& X, double position_sigma_m, double rotation_sigma_rad) {
  Matrix6 J = Matrix6::Zero();
  J.topLeftCorner<3, 3>() = -X.linear();
  J.topRightCorner<3, 3>() = -skew(X.translation());
  J.bottomRightCorner<3, 3>().setIdentity();
  Matrix6 S = Matrix6::Zero();
  S.diagonal() << Eigen::Vector3d::Constant(position_sigma_m * position_sigma_m),
      Eigen::Vector3d::Constant(rotation_sigma_rad * rotation_sigma_rad);
  return J * S * J.transpose();
}

}  // namespace deckloc::est::calib
