#include "estimation/fusion/pose_factors.hpp"

namespace deckloc::est::fusion {

void pose_to_params(const Eigen::Isometry3d& T, double* params) {
  const Eigen::Quaterniond q(T.linear());
  params[0] = T.translation().x();
  params[1] = T.translation().y();
  params[2] = T.translation().z();
  params[3] = q.x();
  params[4] = q.y();
  params[5] = q.z();
  params[6] = q.w();
}

Eigen::Isometry3d params_to_pose(const double* params) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(params[6], params[3], params[4], params[5]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(params[0], params[1], params[2]);
  return T;
}

}  // namespace deckloc::est::fusion
