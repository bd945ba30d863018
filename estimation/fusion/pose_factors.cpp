#include "estimation/fusion/pose_factors.hpp"

#include <ceres/autodiff_cost_function.h>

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

bool PoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  const Eigen::Quaterniond q(x[6], x[3], x[4], x[5]);
  Eigen::Map<Eigen::Matrix<double, kPoseParams, 6, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topLeftCorner<3, 3>() = q.toRotationMatrix();
  const Eigen::Vector3d v = q.vec();
  J.block<3, 3>(3, 3) = 0.5 * (q.w() * Eigen::Matrix3d::Identity() + skew(v));
  J.block<1, 3>(6, 3) = -0.5 * v.transpose();
  return true;
}

bool PoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  const Eigen::Quaterniond q(x[6], x[3], x[4], x[5]);
  Eigen::Map<Eigen::Matrix<double, 6, kPoseParams, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topLeftCorner<3, 3>() = q.toRotationMatrix().transpose();
  const Eigen::Vector3d v = q.vec();
  J.block<3, 3>(3, 3) = 2.0 * (q.w() * Eigen::Matrix3d::Identity() - skew(v));
  J.block<3, 1>(3, 6) = -2.0 * v;
  return true;
}

ceres::CostFunction* BetweenFactor::create(const Eigen::Isometry3d& measured, const Matrix6d& sqrt_information) {
  return new ceres::AutoDiffCostFunction<BetweenFactor, 6, kPoseParams, kPoseParams>(
      new BetweenFactor(measured, sqrt_information));
}

ceres::CostFunction* PriorFactor::create(const Eigen::Isometry3d& prior, const Matrix6d& sqrt_information) {
  return new ceres::AutoDiffCostFunction<PriorFactor, 6, kPoseParams>(new PriorFactor(prior, sqrt_information));
}

}  // namespace deckloc::est::fusion
