// The fusion's failure tests alone: eq. 17, the chi-square quantile and gate, the hysteresis, and
// the composition of visual frames into a node interval.
#include <gtest/gtest.h>

#include <cmath>

#include "estimation/fusion/failure_tests.hpp"
#include "estimation/fusion/visual_interval_composer.hpp"
#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::est::fusion {
namespace {

Eigen::Isometry3d planar(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy(0, 0, yaw);
  T.translation() = Eigen::Vector3d(x, y, 0);
  return T;
}

TEST(FusionMotionModel, Eq17IsOneOnTheModelAndFallsWithEachAxis) {
  MotionModelTestConfig c;
  c.sigma_xy_m = 0.1;
  c.sigma_yaw_rad = 0.02;
  const Eigen::Isometry3d model = planar(0.2, 0.0, 0.01);
  EXPECT_DOUBLE_EQ(motion_model_probability(model, model, c), 1.0);
  // One sigma along x: exp(-1/2).
  EXPECT_NEAR(motion_model_probability(planar(0.3, 0.0, 0.01), model, c), std::exp(-0.5), 1e-12);
  // One sigma along each of x, y and yaw: the product of the three.
  EXPECT_NEAR(motion_model_probability(planar(0.3, 0.1, 0.03), model, c), std::exp(-1.5), 1e-9);
  // Vertical motion and roll are not part of the test (the deck is a plane).
  Eigen::Isometry3d bumped = model;
  bumped.translation().z() += 1.0;
  bumped.linear() = bumped.linear() * rotation_from_rpy(0.05, 0, 0);
  EXPECT_NEAR(motion_model_probability(bumped, model, c), 1.0, 1e-3);
  // The paper's threshold: 0.75 is crossed at sqrt(2 ln(4/3)) = 0.759 sigma.
  EXPECT_GT(motion_model_probability(planar(0.2 + 0.075, 0.0, 0.01), model, c), 0.75);
  EXPECT_LT(motion_model_probability(planar(0.2 + 0.077, 0.0, 0.01), model, c), 0.75);
}

TEST(FusionChiSquare, QuantileMatchesTablesWithinTwoPercent) {
  // chi-square 99.9 % quantiles (z = 3.0902): 6 dof 22.458, 5 dof 20.515, 3 dof 16.266.
  EXPECT_NEAR(chi_square_quantile(6, 3.0902), 22.458, 0.45);
  EXPECT_NEAR(chi_square_quantile(5, 3.0902), 20.515, 0.41);
  EXPECT_NEAR(chi_square_quantile(3, 3.0902), 16.266, 0.33);
}

TEST(FusionChiSquare, DisagreementIsTheMahalanobisDistanceAndSkipsUnobservedDirections) {
  Matrix6d cov = Matrix6d::Identity() * 0.01 * 0.01;  // 1 cm, 10 mrad per axis each
  const Eigen::Isometry3d a = planar(1.0, 0.0, 0.0);
  const Eigen::Isometry3d b = planar(1.03, 0.0, 0.0);  // 3 cm apart along x
  // Σ = 2·(1 cm)²: d² = 0.03² / 0.0002 = 4.5 over 6 directions.
  const Disagreement d = disagreement_of(a, cov, b, cov, 1e3);
  EXPECT_NEAR(d.chi2, 4.5, 1e-6);
  EXPECT_EQ(d.dof, 6);
  // x unobserved by one sensor: the difference along x no longer counts, and one dof less.
  Matrix6d degenerate = cov;
  degenerate(0, 0) += 1e4;
  const Disagreement e = disagreement_of(a, degenerate, b, cov, 1e3);
  EXPECT_LT(e.chi2, 1e-6);
  EXPECT_EQ(e.dof, 5);
}

TEST(FusionSensorGate, OutAtOnceInAgainOnlyAfterConsecutivePasses) {
  SensorGate gate(3);
  EXPECT_TRUE(gate.update(true));
  EXPECT_FALSE(gate.update(false));
  EXPECT_FALSE(gate.update(true));
  EXPECT_TRUE(gate.recovering());
  EXPECT_FALSE(gate.update(true));
  EXPECT_FALSE(gate.update(false));  // a failure restarts the count
  EXPECT_FALSE(gate.recovering());
  EXPECT_FALSE(gate.update(true));
  EXPECT_FALSE(gate.update(true));
  EXPECT_TRUE(gate.update(true));
  EXPECT_TRUE(gate.admitted());
}

TEST(FusionVisualComposer, ComposesFramesAcrossANodeIntervalWithFractionsAtTheEnds) {
  // Constant velocity 1 m/s along x and 0.1 rad/s of yaw, frames every 1/30 s from 0.01 s.
  VisualIntervalComposer composer(64, 0.005);
  const double dt = 1.0 / 30.0;
  Matrix6d frame_cov = Matrix6d::Identity() * 1e-6;
  for (int i = 0; i < 10; ++i) {
    TimedMotion m;
    m.from_s = 0.01 + i * dt;
    m.to_s = m.from_s + dt;
    m.motion = exp_of((Vector6d() << dt, 0, 0, 0, 0, 0.1 * dt).finished());
    m.covariance = frame_cov;
    composer.add(m);
  }
  const std::optional<TimedMotion> v = composer.between(0.05, 0.15);
  ASSERT_TRUE(v.has_value());
  // The exact motion over 0.1 s of a constant twist: a circular arc of 0.1 m, yaw 0.01 rad.
  EXPECT_NEAR(std::atan2(v->motion.linear()(1, 0), v->motion.linear()(0, 0)), 0.01, 1e-9);
  EXPECT_NEAR(v->motion.translation().norm(), 0.1, 1e-5);
  // Three frames' worth of covariance (the pieces add; the small rotation barely mixes them).
  EXPECT_NEAR(v->covariance(0, 0), 3e-6, 2e-7);
  EXPECT_NEAR(v->covariance(5, 5), 3e-6, 1e-9);
  // Not covered: before the first frame, or past the last.
  EXPECT_FALSE(composer.between(0.0, 0.1).has_value());
  EXPECT_FALSE(composer.between(0.3, 0.4).has_value());
}

TEST(FusionVisualComposer, AGapInTheFramesIsNeverBridged) {
  VisualIntervalComposer composer(64, 0.005);
  for (double t : {0.0, 0.1, 0.3, 0.4}) {  // 0.2 -> 0.3 is missing
    TimedMotion m;
    m.from_s = t;
    m.to_s = t + 0.1;
    m.motion.translation().x() = 0.1;
    composer.add(m);
  }
  EXPECT_TRUE(composer.between(0.05, 0.2).has_value());
  EXPECT_FALSE(composer.between(0.15, 0.35).has_value());
  EXPECT_TRUE(composer.between(0.3, 0.45).has_value());
}

}  // namespace
}  // namespace deckloc::est::fusion
