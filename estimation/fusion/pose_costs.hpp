#pragma once
// The graph's pose factors with their Jacobians written out: the same residuals as BetweenFactor
// and PriorFactor (pose_factors.hpp), which stay as the reference the tests hold these to.
// Automatic differentiation of them (14-wide jets over two 7-parameter blocks) was a third of the
// fusion update under perf, at 1.6 ms mean / 2.7 ms p99 for a 10-node window against a 2 ms
// target.
//
// Each residual is r = L·e(A, B) with the relative-pose error
//   e = [R_mᵀ(R_Aᵀ(t_B − t_A) − t_m); 2·vec(q_m⁻¹·q_A⁻¹·q_B)],
// whose Jacobians in the right perturbations of A and B are closed-form. Ceres wants Jacobians in
// the 7 ambient parameters: J_tangent·MinusJacobian(x) is one, because
// MinusJacobian·PlusJacobian = I.
#include <ceres/sized_cost_function.h>

#include <Eigen/Geometry>

#include "estimation/fusion/pose_factors.hpp"

namespace deckloc::est::fusion {

// A pose as the graph stores it: the quaternion as it is in the parameters (not re-derived from
// a rotation matrix, which may flip its sign and with it the residual's).
struct QuaternionPose {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};
QuaternionPose quaternion_pose_of(const double* params);
QuaternionPose quaternion_pose_of(const Eigen::Isometry3d& T);

// The error e of B against A·M and its Jacobians in the right perturbations of A and B.
struct RelativePoseError {
  Vector6d e;
  Matrix6d d_a, d_b;
};
RelativePoseError relative_pose_error(const QuaternionPose& A, const QuaternionPose& B, const QuaternionPose& M);

// T_b against T_a·M (BetweenFactor).
class BetweenCost final : public ceres::SizedCostFunction<6, kPoseParams, kPoseParams> {
 public:
  BetweenCost(const Eigen::Isometry3d& measured, const Matrix6d& sqrt_information)
      : M_(quaternion_pose_of(measured)), L_(sqrt_information) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  QuaternionPose M_;
  Matrix6d L_;
};

// T against a fixed pose P (PriorFactor).
class PosePriorCost final : public ceres::SizedCostFunction<6, kPoseParams> {
 public:
  PosePriorCost(const Eigen::Isometry3d& prior, const Matrix6d& sqrt_information)
      : P_(quaternion_pose_of(prior)), L_(sqrt_information) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  QuaternionPose P_;
  Matrix6d L_;
};

}  // namespace deckloc::est::fusion
