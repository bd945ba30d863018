#include "estimation/visual_odometry/stereo_reprojection_cost.hpp"

#include <Eigen/Geometry>

#include "estimation/geometry/quaternion_rotation_jacobian.hpp"

namespace deckloc::est::vo {

template <int kRows>
bool StereoReprojectionCost<kRows>::Evaluate(double const* const* parameters, double* residuals,
                                             double** jacobians) const {
  const double* pose = parameters[0];
  // X_c = R^T (X_w - t): the conjugate quaternion rotates; d/dq = d/dq_conj diag(-1, -1, -1, 1).
  const double q_conj[4] = {-pose[0], -pose[1], -pose[2], pose[3]};
  const Eigen::Vector3d t(pose[4], pose[5], pose[6]);
  Eigen::Vector3d X;
  Eigen::Matrix<double, 3, 4> D = rotated_point_jacobian(q_conj, o_.point_w - t, X);
  const double inv_sigma = 1.0 / o_.sigma_px, iz = 1.0 / X.z();
  residuals[0] = (o_.u - (K_.fx * X.x() * iz + K_.cx)) * inv_sigma;
  residuals[1] = (o_.v - (K_.fy * X.y() * iz + K_.cy)) * inv_sigma;
  if constexpr (kRows == 3) residuals[2] = (o_.u_right - (K_.fx * (X.x() - K_.baseline_m) * iz + K_.cx)) * inv_sigma;
  if (jacobians == nullptr || jacobians[0] == nullptr) return true;
  D.leftCols<3>() *= -1.0;
  // dX_c/dt = -R^T: the columns of d(R(q_conj) v)/dv, the rotation of q_conj.
  const Eigen::Matrix3d Rt = Eigen::Quaterniond(q_conj[3], q_conj[0], q_conj[1], q_conj[2]).toRotationMatrix();
  // dr/dX_c = -(1 / sigma) d(pi)/dX_c (eq. 11).
  Eigen::Matrix<double, kRows, 3> dr_dX;
  dr_dX.row(0) << K_.fx * iz, 0.0, -K_.fx * X.x() * iz * iz;
  dr_dX.row(1) << 0.0, K_.fy * iz, -K_.fy * X.y() * iz * iz;
  if constexpr (kRows == 3) dr_dX.row(2) << K_.fx * iz, 0.0, -K_.fx * (X.x() - K_.baseline_m) * iz * iz;
  dr_dX *= -inv_sigma;
  Eigen::Map<Eigen::Matrix<double, kRows, 7, Eigen::RowMajor>> J(jacobians[0]);
  J.template leftCols<4>() = dr_dX * D;
  J.template rightCols<3>() = -dr_dX * Rt;
  return true;
}

template class StereoReprojectionCost<2>;
template class StereoReprojectionCost<3>;

}  // namespace deckloc::est::vo
