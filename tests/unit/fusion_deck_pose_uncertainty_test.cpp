// The fused pose's covariance (body frame, right perturbation) as deck-axes sigmas: against the
// spread of poses perturbed by it, to first order, for a tilted and turned body.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimation/fusion/deck_pose_uncertainty.hpp"
#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::est::fusion {
namespace {

double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

Eigen::Isometry3d pose(double roll, double pitch, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy(roll, pitch, yaw);
  T.translation() = Eigen::Vector3d(-40.0, 12.0, 0.3);
  return T;
}

TEST(DeckPoseUncertainty, AtTheIdentityItIsTheCovarianceItself) {
  Matrix6d c = Matrix6d::Zero();
  c.diagonal() << 0.04, 0.01, 0.0025, 1e-4, 4e-4, 9e-4;
  c(0, 1) = c(1, 0) = 0.005;
  const DeckPoseUncertainty u = deck_pose_uncertainty(Eigen::Isometry3d::Identity(), c);
  EXPECT_TRUE(u.position_covariance.isApprox(c.topLeftCorner<3, 3>()));
  EXPECT_NEAR(u.yaw_variance, 9e-4, 1e-15);
}

TEST(DeckPoseUncertainty, TurningTheBodyTurnsTheEllipse) {
  // 0.2 m along the body's x, 0.01 m across: heading 90 degrees, so 0.2 m along the deck's y.
  Matrix6d c = Matrix6d::Zero();
  c.diagonal() << 0.04, 1e-4, 1e-4, 1e-6, 1e-6, 1e-6;
  const DeckPoseUncertainty u = deck_pose_uncertainty(pose(0, 0, M_PI / 2), c);
  EXPECT_NEAR(u.position_covariance(0, 0), 1e-4, 1e-12);
  EXPECT_NEAR(u.position_covariance(1, 1), 0.04, 1e-12);
  EXPECT_NEAR(u.position_covariance(0, 1), 0.0, 1e-12);
}

TEST(DeckPoseUncertainty, MatchesTheSpreadOfPerturbedPosesWhenTilted) {
  // Pitched 25 degrees and rolled 10: rotations about the body's x and y move the heading too.
  const Eigen::Isometry3d T = pose(0.17, 0.44, 2.1);
  Matrix6d c = Matrix6d::Zero();
  c.diagonal() << 0.01, 0.02, 0.005, 4e-6, 1e-6, 9e-6;
  c(3, 4) = c(4, 3) = 1e-6;
  c(0, 2) = c(2, 0) = -0.003;
  const DeckPoseUncertainty u = deck_pose_uncertainty(T, c);

  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  const Eigen::LLT<Matrix6d> llt(c);
  ASSERT_EQ(llt.info(), Eigen::Success);
  const Matrix6d L = llt.matrixL();
  constexpr int kSamples = 200000;
  Eigen::Matrix3d position = Eigen::Matrix3d::Zero();
  double yaw = 0;
  for (int i = 0; i < kSamples; ++i) {
    Vector6d z;
    for (int k = 0; k < 6; ++k) z[k] = normal(rng);
    const Vector6d d = L * z;
    // T ⊞ δ = T·(Exp(δθ), δt) (se3_tangent.hpp).
    const Eigen::Vector3d p = T.translation() + T.linear() * d.head<3>() - T.translation();
    const Eigen::Matrix3d R =
        T.linear() * Eigen::AngleAxisd(d.tail<3>().norm(), d.tail<3>().normalized()).matrix();
    const double dy = std::remainder(yaw_of(R) - yaw_of(T.linear()), 2 * M_PI);
    position += p * p.transpose();
    yaw += dy * dy;
  }
  position /= kSamples;
  yaw /= kSamples;
  // Sampling error of a variance: ~sqrt(2 / N) = 0.3 % of it.
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(u.position_covariance(r, k), position(r, k), 2e-4) << r << "," << k;
  }
  EXPECT_NEAR(u.yaw_variance, yaw, 0.02 * yaw);
  // The deck-vertical part of the rotation alone would be off: at 25 degrees of pitch a turn
  // about the body's z moves the heading by 1 / cos(pitch) of it (the tan(pitch) term), where
  // the deck's vertical sees cos(pitch) of it.
  const Eigen::Matrix3d rotation_deck =
      T.linear() * c.bottomRightCorner<3, 3>() * T.linear().transpose();
  EXPECT_GT(std::abs(rotation_deck(2, 2) - yaw), 0.1 * yaw);
}

}  // namespace
}  // namespace deckloc::est::fusion
