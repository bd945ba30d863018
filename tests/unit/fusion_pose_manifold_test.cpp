// The fusion's pose manifold: its hand-written Jacobians against numerical derivatives of its
// own Plus and Minus, at poses away from the identity.
#include <gtest/gtest.h>

#include "estimation/fusion/pose_factors.hpp"
#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::est::fusion {
namespace {

Eigen::Isometry3d some_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy(0.3, -0.5, 2.4);
  T.translation() = Eigen::Vector3d(120.0, -14.0, 3.2);
  return T;
}

TEST(PoseManifold, PlusJacobianIsTheDerivativeOfPlusAtZero) {
  const PoseManifold m;
  double x[kPoseParams];
  pose_to_params(some_pose(), x);
  Eigen::Matrix<double, kPoseParams, 6, Eigen::RowMajor> J;
  ASSERT_TRUE(m.PlusJacobian(x, J.data()));
  constexpr double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    double dp[6] = {0, 0, 0, 0, 0, 0}, dm[6] = {0, 0, 0, 0, 0, 0};
    dp[k] = h;
    dm[k] = -h;
    double xp[kPoseParams], xm[kPoseParams];
    m.Plus(x, dp, xp);
    m.Plus(x, dm, xm);
    for (int i = 0; i < kPoseParams; ++i) EXPECT_NEAR(J(i, k), (xp[i] - xm[i]) / (2 * h), 1e-6) << i << "," << k;
  }
}

TEST(PoseManifold, MinusJacobianIsTheDerivativeOfMinusAndInvertsPlus) {
  const PoseManifold m;
  double x[kPoseParams];
  pose_to_params(some_pose(), x);
  Eigen::Matrix<double, 6, kPoseParams, Eigen::RowMajor> Jm;
  Eigen::Matrix<double, kPoseParams, 6, Eigen::RowMajor> Jp;
  ASSERT_TRUE(m.MinusJacobian(x, Jm.data()));
  ASSERT_TRUE(m.PlusJacobian(x, Jp.data()));
  EXPECT_LT((Jm * Jp - Eigen::Matrix<double, 6, 6>::Identity()).norm(), 1e-12);
  // Along the manifold: d/dδ of Minus(Plus(x, δ), x) at 0 is Jm·Jp = I; and Minus's derivative
  // along any ambient direction that stays on the manifold agrees with Jm.
  constexpr double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    double d[6] = {0, 0, 0, 0, 0, 0};
    d[k] = h;
    double y[kPoseParams], back[6];
    m.Plus(x, d, y);
    m.Minus(y, x, back);
    Eigen::Matrix<double, kPoseParams, 1> dy;
    for (int i = 0; i < kPoseParams; ++i) dy(i) = y[i] - x[i];
    const Eigen::Matrix<double, 6, 1> predicted = Jm * dy;
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(back[i], i == k ? h : 0.0, 1e-10);
      EXPECT_NEAR(predicted(i), back[i], 1e-10) << i << "," << k;
    }
  }
}

}  // namespace
}  // namespace deckloc::est::fusion
