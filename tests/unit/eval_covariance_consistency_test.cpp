// The consistency of a reported covariance (NEES) on errors drawn from known covariances: honest,
// pessimistic and optimistic reports, and the poses it cannot judge.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "estimation/evaluation/covariance_consistency.hpp"

namespace deckloc::est {
namespace {

struct Drawn {
  std::vector<AssociatedPose> pairs;
  std::vector<ReportedPoseUncertainty> reported;
};

// Errors drawn from `truth` (horizontal, heading sigma `yaw_sigma`), reported as `reported_scale`
// times that covariance.
Drawn draw(int n, const Eigen::Matrix2d& truth, double yaw_sigma, double reported_scale,
           unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  const Eigen::Matrix2d L = truth.llt().matrixL();
  Drawn d;
  for (int i = 0; i < n; ++i) {
    AssociatedPose p;
    p.t = 0.1 * i;
    p.gt_pose = Eigen::Isometry3d::Identity();
    p.gt_pose.translation() << 3.0 * i, -2.0, 0.4;
    p.gt_pose.linear() = Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitZ()).matrix();
    p.est_pose = p.gt_pose;
    p.est_pose.translation().head<2>() += L * Eigen::Vector2d(normal(rng), normal(rng));
    p.est_pose.linear() =
        Eigen::AngleAxisd(0.01 * i + yaw_sigma * normal(rng), Eigen::Vector3d::UnitZ()).matrix();
    d.pairs.push_back(p);
    ReportedPoseUncertainty u;
    u.t = p.t;
    u.horizontal_covariance = reported_scale * truth;
    u.yaw_variance = reported_scale * yaw_sigma * yaw_sigma;
    d.reported.push_back(u);
  }
  return d;
}

Eigen::Matrix2d some_covariance() {
  return (Eigen::Matrix2d() << 0.04, 0.012, 0.012, 0.01).finished();
}

TEST(CovarianceConsistency, AnHonestCovarianceGivesNeesTwoAndOneAndNinetyFivePercentInside) {
  const Drawn d = draw(20000, some_covariance(), 0.003, 1.0, 3);
  const CovarianceConsistency c = covariance_consistency(d.pairs, d.reported);
  EXPECT_EQ(c.samples, 20000u);
  EXPECT_EQ(c.without_uncertainty, 0u);
  // Standard error of the mean of a chi-square(2): 2 / sqrt(N) = 0.014.
  EXPECT_NEAR(c.mean_horizontal_nees, 2.0, 0.05);
  EXPECT_NEAR(c.fraction_within_95, 0.95, 0.005);
  EXPECT_NEAR(c.mean_yaw_nees, 1.0, 0.04);
  EXPECT_NEAR(c.rms_horizontal_sigma_m, std::sqrt(0.05), 1e-12);
  EXPECT_NEAR(c.rms_horizontal_error_m, std::sqrt(0.05), 0.005);
  // The series: one sample per pose, its 95 % radius from the ellipse's long axis (eigenvalues
  // of [[0.04, 0.012], [0.012, 0.01]]: 0.025 +- sqrt(0.015^2 + 0.012^2)).
  ASSERT_EQ(c.series.size(), 20000u);
  const double largest = 0.025 + std::sqrt(0.015 * 0.015 + 0.012 * 0.012);
  EXPECT_NEAR(c.series[7].radius_95_m, std::sqrt(kChiSquare2Dof95 * largest), 1e-12);
  const Eigen::Vector2d e7 =
      (d.pairs[7].est_pose.translation() - d.pairs[7].gt_pose.translation()).head<2>();
  EXPECT_NEAR(c.series[7].horizontal_error_m, e7.norm(), 1e-12);
  EXPECT_DOUBLE_EQ(c.series[7].t, d.pairs[7].t);
}

TEST(CovarianceConsistency, APessimisticCovarianceGivesASmallNeesAndAnOptimisticOneALargeOne) {
  const Drawn pessimistic = draw(20000, some_covariance(), 0.003, 4.0, 5);
  const CovarianceConsistency p = covariance_consistency(pessimistic.pairs, pessimistic.reported);
  EXPECT_NEAR(p.mean_horizontal_nees, 0.5, 0.02);
  EXPECT_NEAR(p.mean_yaw_nees, 0.25, 0.01);
  EXPECT_GT(p.fraction_within_95, 0.999);
  const Drawn optimistic = draw(20000, some_covariance(), 0.003, 0.25, 5);
  const CovarianceConsistency o = covariance_consistency(optimistic.pairs, optimistic.reported);
  EXPECT_NEAR(o.mean_horizontal_nees, 8.0, 0.25);
  EXPECT_NEAR(o.fraction_within_95, 1.0 - std::exp(-0.25 * 5.991464547107979 / 2.0), 0.01);
}

TEST(CovarianceConsistency, PosesWithoutOrWithAnUnusableUncertaintyAreCountedNotJudged) {
  Drawn d = draw(10, some_covariance(), 0.003, 1.0, 9);
  d.reported.erase(d.reported.begin() + 4);                       // pose 4 has none
  d.reported[6].horizontal_covariance << 0.01, 0.02, 0.02, 0.01;  // pose 7: not positive definite
  d.reported[7].yaw_variance = 0.0;                               // pose 8: no heading variance
  const CovarianceConsistency c = covariance_consistency(d.pairs, d.reported);
  EXPECT_EQ(c.samples, 7u);
  EXPECT_EQ(c.without_uncertainty, 1u);
  EXPECT_EQ(c.invalid_uncertainty, 2u);
  // A report a millisecond away is not this pose's.
  Drawn shifted = draw(3, some_covariance(), 0.003, 1.0, 9);
  for (ReportedPoseUncertainty& u : shifted.reported) u.t += 1e-3;
  const CovarianceConsistency s = covariance_consistency(shifted.pairs, shifted.reported);
  EXPECT_EQ(s.samples, 0u);
  EXPECT_EQ(s.without_uncertainty, 3u);
  EXPECT_EQ(s.mean_horizontal_nees, 0.0);
}

TEST(CovarianceConsistency, ReportsOutOfTimeOrderAreRefused) {
  Drawn d = draw(3, some_covariance(), 0.003, 1.0, 1);
  std::swap(d.reported[0], d.reported[2]);
  EXPECT_THROW(covariance_consistency(d.pairs, d.reported), std::invalid_argument);
}

}  // namespace
}  // namespace deckloc::est
