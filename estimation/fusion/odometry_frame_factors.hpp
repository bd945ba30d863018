#pragma once
// The factors that tie an odometry's own trajectory to the fused nodes, and the linearised prior
// that the fixed-lag window keeps of everything it has marginalised.
//
// Why poses and not increments: both odometries register against a local map (the lidar's
// scan-to-map, the camera's local map points), so their error is mostly white around a slowly
// drifting trajectory — an interval's motion error is the difference of two pose errors, and
// consecutive intervals' errors are anti-correlated. Between factors treat them as independent:
// whenever a gate leaves one sensor out for one interval and the other for the next, the errors
// stop cancelling and the fused path walks away (the nominal deck, 20 s: fused 0.070 m against
// the camera's 0.019 m and the lidar's 0.043 m). Instead each sensor's trajectory Z_j (its motions
// composed since it was admitted, in the body frame) is a measurement of the node pose through an
// unknown offset O_j = T_deck_odometry of that trajectory at that node: T_j ≈ O_j·Z_j, with white
// noise per node, while O_j follows a random walk from node to node (the odometry's drift).
// One offset per node and not one per window: within a window of 1 s an odometry drifts by more
// than its white noise, and a rigid frame forced the nodes to the mean of the two rigid shapes
// (clean streams over a minute, fused 0.31 m against the camera's 0.26 m and the lidar's 0.13 m).
#include <ceres/autodiff_cost_function.h>

#include <Eigen/Geometry>

#include "estimation/fusion/pose_factors.hpp"

namespace deckloc::est::fusion {

// The largest linearised prior: the oldest node and one offset per sensor.
inline constexpr int kMaxPriorBlocks = 3;
using PriorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6 * kMaxPriorBlocks, 6 * kMaxPriorBlocks>;
using PriorVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6 * kMaxPriorBlocks, 1>;
using PriorSlots = Eigen::Matrix<double, 6 * kMaxPriorBlocks, 6 * kMaxPriorBlocks>;
using PriorSlotVector = Eigen::Matrix<double, 6 * kMaxPriorBlocks, 1>;

// One sensor's trajectory pose Z_j (T_odometry_body at node j) against the node T_j and the
// sensor's offset O: e = Log((O·Z_j)⁻¹·T_j) (right perturbation of T_j: body frame), r = L·e.
struct OdometryFramePoseFactor {
  OdometryFramePoseFactor(const Eigen::Isometry3d& Z, const Matrix6d& sqrt_information)
      : t_z(Z.translation()), q_z(Eigen::Quaterniond(Z.linear())), L(sqrt_information) {}

  template <typename T>
  bool operator()(const T* offset, const T* node, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_o(offset), t_n(node);
    const Eigen::Map<const Eigen::Quaternion<T>> q_o(offset + 3), q_n(node + 3);
    const Eigen::Quaternion<T> q_oz = q_o * q_z.cast<T>();
    const Eigen::Matrix<T, 3, 1> t_oz = t_o + q_o * t_z.cast<T>();
    const Eigen::Quaternion<T> q_oz_inv = q_oz.conjugate();
    Eigen::Matrix<T, 6, 1> e;
    e.template head<3>() = q_oz_inv * (t_n - t_oz);
    e.template tail<3>() = T(2.0) * (q_oz_inv * q_n).vec();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r = L.cast<T>() * e;
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Isometry3d& Z, const Matrix6d& sqrt_information) {
    return new ceres::AutoDiffCostFunction<OdometryFramePoseFactor, 6, kPoseParams, kPoseParams>(
        new OdometryFramePoseFactor(Z, sqrt_information));
  }

  Eigen::Vector3d t_z;
  Eigen::Quaterniond q_z;
  Matrix6d L;
};

// The drift of one sensor's frame over a node interval: its frames O_a (previous node) and O_b
// (this node) seen from the body at this node, e = Log((O_a·Z_b)⁻¹·(O_b·Z_b)), r = L·e. In the body
// frame because that is where an odometry's drift happens: a heading error turns its frame about
// the body, not about its origin, which may lie a kilometre behind.
struct OdometryFrameWalkFactor {
  OdometryFrameWalkFactor(const Eigen::Isometry3d& Z, const Matrix6d& sqrt_information)
      : t_z(Z.translation()), q_z(Eigen::Quaterniond(Z.linear())), between(Eigen::Isometry3d::Identity(), sqrt_information) {}

  template <typename T>
  bool operator()(const T* offset_a, const T* offset_b, T* residual) const {
    T pa[kPoseParams], pb[kPoseParams];
    through(offset_a, pa);
    through(offset_b, pb);
    return between(pa, pb, residual);
  }

  // O·Z as parameters [t; q].
  template <typename T>
  void through(const T* offset, T* out) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_o(offset);
    const Eigen::Map<const Eigen::Quaternion<T>> q_o(offset + 3);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> t(out);
    Eigen::Map<Eigen::Quaternion<T>> q(out + 3);
    t = t_o + q_o * t_z.cast<T>();
    q = q_o * q_z.cast<T>();
  }

  static ceres::CostFunction* create(const Eigen::Isometry3d& Z, const Matrix6d& sqrt_information) {
    return new ceres::AutoDiffCostFunction<OdometryFrameWalkFactor, 6, kPoseParams, kPoseParams>(
        new OdometryFrameWalkFactor(Z, sqrt_information));
  }

  Eigen::Vector3d t_z;
  Eigen::Quaterniond q_z;
  BetweenFactor between;
};

// What marginalisation leaves behind, as a Gaussian over the tangent δ = [x_1 ⊟ x̄_1; …] of
// kBlocks poses at their linearisation points x̄: cost ½δᵀHδ + gᵀδ = ½‖L·δ + L⁻ᵀg‖² + const
// (H = LᵀL). Fixed-size automatic differentiation per block count: the dynamic kind, with its
// passes over 7-parameter strides, made the whole update several times slower.
template <int kBlocks>
struct LinearisedPriorFactor {
  LinearisedPriorFactor(const double* linearisation_points, const PriorMatrix& sqrt_information,
                        const PriorVector& offset)
      : L(sqrt_information.template topLeftCorner<6 * kBlocks, 6 * kBlocks>()),
        r0(offset.template head<6 * kBlocks>()) {
    for (int i = 0; i < kBlocks * kPoseParams; ++i) x_bar[i] = linearisation_points[i];
  }

  template <typename T>
  bool evaluate(const T* const* x, T* residual) const {
    const RightPerturbedPose manifold;
    Eigen::Matrix<T, 6 * kBlocks, 1> delta;
    for (int b = 0; b < kBlocks; ++b) {
      T bar[kPoseParams];
      for (int i = 0; i < kPoseParams; ++i) bar[i] = T(x_bar[b * kPoseParams + i]);
      manifold.Minus(x[b], bar, delta.data() + 6 * b);
    }
    Eigen::Map<Eigen::Matrix<T, 6 * kBlocks, 1>> r(residual);
    r = L.template cast<T>() * delta + r0.template cast<T>();
    return true;
  }
  template <typename T>
  bool operator()(const T* x0, T* residual) const {
    const T* x[] = {x0};
    return evaluate(x, residual);
  }
  template <typename T>
  bool operator()(const T* x0, const T* x1, T* residual) const {
    const T* x[] = {x0, x1};
    return evaluate(x, residual);
  }
  template <typename T>
  bool operator()(const T* x0, const T* x1, const T* x2, T* residual) const {
    const T* x[] = {x0, x1, x2};
    return evaluate(x, residual);
  }

  Eigen::Matrix<double, 6 * kBlocks, 6 * kBlocks> L;
  Eigen::Matrix<double, 6 * kBlocks, 1> r0;
  double x_bar[kPoseParams * kBlocks] = {};
};

// The prior's cost function over `blocks` (1 to kMaxPriorBlocks) pose blocks, added in order.
inline ceres::CostFunction* linearised_prior(int blocks, const double* linearisation_points, const PriorMatrix& L,
                                             const PriorVector& r0) {
  switch (blocks) {
    case 1:
      return new ceres::AutoDiffCostFunction<LinearisedPriorFactor<1>, 6, kPoseParams>(
          new LinearisedPriorFactor<1>(linearisation_points, L, r0));
    case 2:
      return new ceres::AutoDiffCostFunction<LinearisedPriorFactor<2>, 12, kPoseParams, kPoseParams>(
          new LinearisedPriorFactor<2>(linearisation_points, L, r0));
    default:
      return new ceres::AutoDiffCostFunction<LinearisedPriorFactor<3>, 18, kPoseParams, kPoseParams, kPoseParams>(
          new LinearisedPriorFactor<3>(linearisation_points, L, r0));
  }
}

}  // namespace deckloc::est::fusion
