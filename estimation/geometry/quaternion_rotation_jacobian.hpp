#pragma once
// d(R p)/d[qx qy qz qw] of the unit-quaternion rotation R p = p + 2w (v x p) + 2 v x (v x p)
// (q = [v; w], Eigen's storage order), the formula ceres::UnitQuaternionRotatePoint and Eigen's
// q * p evaluate, so Jacobians built on it equal the automatic ones of cost functors written with
// either. Also returns R p. Shared by the hand-differentiated costs of the lidar and the visual
// odometry.
#include <Eigen/Core>

namespace deckloc::est {

inline Eigen::Matrix<double, 3, 4> rotated_point_jacobian(const double* q_xyzw, const Eigen::Vector3d& p,
                                                           Eigen::Vector3d& Rp) {
  const Eigen::Vector3d v(q_xyzw[0], q_xyzw[1], q_xyzw[2]);
  const double w = q_xyzw[3];
  const Eigen::Vector3d vxp = v.cross(p);
  Rp = p + 2.0 * w * vxp + 2.0 * v.cross(vxp);
  Eigen::Matrix3d p_skew;
  p_skew << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
  Eigen::Matrix<double, 3, 4> D;
  D.leftCols<3>() = -2.0 * w * p_skew +
                    2.0 * (v * p.transpose() + v.dot(p) * Eigen::Matrix3d::Identity() - 2.0 * p * v.transpose());
  D.col(3) = 2.0 * vxp;
  return D;
}

}  // namespace deckloc::est
