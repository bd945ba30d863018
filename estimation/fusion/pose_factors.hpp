#pragma once
// The Ceres pieces of the fusion graph. A node is T_deck_body stored as [tx ty tz qx qy qz qw]
// and perturbed on the right with δ = [δt; δθ] (se3_tangent.hpp), so a node's covariance from the
// solver is in the body frame, as the odometries' covariances are.
#include <ceres/cost_function.h>
#include <ceres/manifold.h>
#include <ceres/rotation.h>

#include <Eigen/Geometry>

#include "estimation/fusion/se3_tangent.hpp"

namespace deckloc::est::fusion {

inline constexpr int kPoseParams = 7;

// T ⊞ δ = T·(Exp(δθ), δt): t' = t + R·δt, q' = q·Exp(δθ).
struct RightPerturbedPose {
  template <typename T>
  bool Plus(const T* x, const T* delta, T* x_plus) const {
    T dq_wxyz[4];
    ceres::AngleAxisToQuaternion(delta + 3, dq_wxyz);
    const Eigen::Quaternion<T> dq(dq_wxyz[0], dq_wxyz[1], dq_wxyz[2], dq_wxyz[3]);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(x), dt(delta);
    const Eigen::Map<const Eigen::Quaternion<T>> q(x + 3);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> t_out(x_plus);
    Eigen::Map<Eigen::Quaternion<T>> q_out(x_plus + 3);
    t_out = t + q * dt;
    q_out = (q * dq).normalized();
    return true;
  }
  template <typename T>
  bool Minus(const T* y, const T* x, T* y_minus_x) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> tx(x), ty(y);
    const Eigen::Map<const Eigen::Quaternion<T>> qx(x + 3), qy(y + 3);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> dt(y_minus_x);
    dt = qx.conjugate() * (ty - tx);
    const Eigen::Quaternion<T> dq = qx.conjugate() * qy;
    const T dq_wxyz[4] = {dq.w(), dq.x(), dq.y(), dq.z()};
    ceres::QuaternionToAngleAxis(dq_wxyz, y_minus_x + 3);
    return true;
  }
};
// The manifold of RightPerturbedPose with its Jacobians at δ = 0 written out: automatic
// differentiation of Plus was a tenth of the whole fusion update (bench_fusion under perf).
class PoseManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPoseParams; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    return RightPerturbedPose().Plus(x, delta, x_plus_delta);
  }
  // ∂(x ⊞ δ)/∂δ at δ = 0, 7x6 row-major: t' = t + R·δt gives R; q' = q·(1, δθ/2) gives
  // ½·(q_w·I + [q_v]×) for the vector part and -½·q_vᵀ for w.
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    return RightPerturbedPose().Minus(y, x, y_minus_x);
  }
  // ∂(y ⊟ x)/∂y at y = x, 6x7 row-major: Rᵀ for t; 2·vec(q_x⁻¹·q_y) gives 2·(q_w·I - [q_v]×) and
  // -2·q_v for w. Its product with PlusJacobian is the identity.
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

void pose_to_params(const Eigen::Isometry3d& T, double* params);
Eigen::Isometry3d params_to_pose(const double* params);

// Between factor on nodes a and b with a measured motion M = T_a_b (body frame):
//   e = Log(M⁻¹ · T_a⁻¹ · T_b) ≈ [R_Mᵀ (t_ab − t_M); 2·vec(q_M⁻¹ q_ab)],   r = L·e,
// where L is the square-root information of the measurement's covariance (LᵀL = Σ⁻¹), so that
// ‖r‖² is e's Mahalanobis distance (the odometry's covariance is in M's own frame, as e is).
struct BetweenFactor {
  BetweenFactor(const Eigen::Isometry3d& measured, const Matrix6d& sqrt_information)
      : t_m(measured.translation()), q_m(Eigen::Quaterniond(measured.linear())), L(sqrt_information) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> ta(a), tb(b);
    const Eigen::Map<const Eigen::Quaternion<T>> qa(a + 3), qb(b + 3);
    const Eigen::Quaternion<T> qa_inv = qa.conjugate();
    const Eigen::Matrix<T, 3, 1> t_ab = qa_inv * (tb - ta);
    const Eigen::Quaternion<T> q_ab = qa_inv * qb;
    const Eigen::Quaternion<T> q_m_inv = q_m.conjugate().cast<T>();
    Eigen::Matrix<T, 6, 1> e;
    e.template head<3>() = q_m_inv * (t_ab - t_m.cast<T>());
    e.template tail<3>() = T(2.0) * (q_m_inv * q_ab).vec();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r = L.cast<T>() * e;
    return true;
  }

  // Its automatic differentiation (pose_factors.cpp: instantiated there once, not in every file
  // that includes this header, where it cost ~5 s of compile time each).
  static ceres::CostFunction* create(const Eigen::Isometry3d& measured, const Matrix6d& sqrt_information);

  Eigen::Vector3d t_m;
  Eigen::Quaterniond q_m;
  Matrix6d L;
};

// Prior on one node: e = Log(P⁻¹·T), r = L·e — the marginalised past (or the initial pose), which
// also fixes the gauge: without it every node could move together.
struct PriorFactor {
  PriorFactor(const Eigen::Isometry3d& prior, const Matrix6d& sqrt_information)
      : between(Eigen::Isometry3d::Identity(), sqrt_information), prior_params{} {
    pose_to_params(prior, prior_params);
  }
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    T p[kPoseParams];
    for (int i = 0; i < kPoseParams; ++i) p[i] = T(prior_params[i]);
    return between(p, x, residual);
  }
  static ceres::CostFunction* create(const Eigen::Isometry3d& prior, const Matrix6d& sqrt_information);
  BetweenFactor between;
  double prior_params[kPoseParams];
};

}  // namespace deckloc::est::fusion
