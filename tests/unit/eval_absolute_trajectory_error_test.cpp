#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimation/evaluation/absolute_trajectory_error.hpp"
#include "estimation/evaluation/error_statistics.hpp"
#include "eval_test_trajectories.hpp"

namespace deckloc::est {
namespace {

constexpr double kTolerance = 1e-9;

// Pairs each gt pose with `estimate_of(index, gt pose)` at the same time.
template <typename EstimateOf>
std::vector<AssociatedPose> pair_with(const Trajectory& gt, EstimateOf estimate_of) {
  std::vector<AssociatedPose> pairs;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    pairs.push_back({gt[i].t, gt[i].T, estimate_of(i, gt[i].T)});
  }
  return pairs;
}

Eigen::Isometry3d translated(const Eigen::Isometry3d& T, const Eigen::Vector3d& offset) {
  Eigen::Isometry3d moved = T;
  moved.translation() += offset;
  return moved;
}

TEST(EvalErrorStatistics, HandComputedFiguresForEvenAndOddCounts) {
  const ErrorStatistics even = summarize_errors({0.5, 0.1, 0.2, 0.2});
  EXPECT_EQ(even.count, 4u);
  EXPECT_NEAR(even.mean, 0.25, kTolerance);
  EXPECT_NEAR(even.median, 0.2, kTolerance);
  EXPECT_NEAR(even.rmse, std::sqrt((0.25 + 0.01 + 0.04 + 0.04) / 4.0), kTolerance);
  EXPECT_NEAR(even.max, 0.5, kTolerance);

  EXPECT_NEAR(summarize_errors({3.0, 1.0, 2.0}).median, 2.0, kTolerance);
  EXPECT_NEAR(summarize_errors({4.0, 1.0, 3.0, 2.0}).median, 2.5, kTolerance);
  EXPECT_EQ(summarize_errors({}).count, 0u);
}

TEST(EvalAte, ConstantOffsetIsTheUnalignedErrorAndAlignsAway) {
  const Trajectory gt = test::make_curved_trajectory();
  const Eigen::Vector3d offset(0.3, -0.4, 0.0);  // 0.5 m
  const AbsoluteTrajectoryError ate = compute_absolute_trajectory_error(pair_with(
      gt, [&](std::size_t, const Eigen::Isometry3d& T) { return translated(T, offset); }));

  EXPECT_EQ(ate.unaligned.position_m.count, gt.size());
  EXPECT_NEAR(ate.unaligned.position_m.rmse, 0.5, kTolerance);
  EXPECT_NEAR(ate.unaligned.position_m.mean, 0.5, kTolerance);
  EXPECT_NEAR(ate.unaligned.position_m.median, 0.5, kTolerance);
  EXPECT_NEAR(ate.unaligned.position_m.max, 0.5, kTolerance);
  EXPECT_NEAR(ate.unaligned.rotation_deg.rmse, 0.0, kTolerance);

  ASSERT_TRUE(ate.alignment_valid);
  EXPECT_NEAR(ate.aligned.position_m.rmse, 0.0, kTolerance);
  EXPECT_NEAR(ate.aligned.position_m.max, 0.0, kTolerance);
  EXPECT_NEAR(ate.aligned.rotation_deg.rmse, 0.0, 1e-6);
  EXPECT_TRUE(ate.T_gt_est.translation().isApprox(-offset, kTolerance));
}

TEST(EvalAte, RigidlyTransformedCopyAlignsToZero) {
  const Trajectory gt = test::make_curved_trajectory();
  Eigen::Isometry3d T_est_gt = Eigen::Isometry3d::Identity();
  T_est_gt.linear() = rotation_from_rpy(0.2, -0.1, 1.2);
  T_est_gt.translation() = Eigen::Vector3d(5.0, -3.0, 2.0);
  const AbsoluteTrajectoryError ate = compute_absolute_trajectory_error(
      pair_with(gt, [&](std::size_t, const Eigen::Isometry3d& T) { return T_est_gt * T; }));

  EXPECT_GT(ate.unaligned.position_m.rmse, 1.0);
  EXPECT_NEAR(ate.unaligned.rotation_deg.rmse, rotation_angle(T_est_gt) * 180.0 / M_PI, 1e-6);
  ASSERT_TRUE(ate.alignment_valid);
  EXPECT_NEAR(ate.aligned.position_m.rmse, 0.0, kTolerance);
  EXPECT_NEAR(ate.aligned.rotation_deg.rmse, 0.0, 1e-6);
  EXPECT_TRUE(ate.rotation_about_path_determined);
  EXPECT_TRUE(ate.T_gt_est.isApprox(T_est_gt.inverse(), kTolerance));
}

TEST(EvalAte, AStraightRunLeavesTheRollAboutItFreeAndTheAlignedRotationUnreported) {
  // 20 m along x; the estimate wanders 3 cm across it and up, and is turned 0.5 degrees in yaw.
  const Trajectory gt = test::make_straight_line(20.0, 0.2, 0.1);
  const Eigen::Matrix3d yaw = rotation_from_rpy(0.0, 0.0, 0.5 * M_PI / 180.0);
  const AbsoluteTrajectoryError ate = compute_absolute_trajectory_error(
      pair_with(gt, [&](std::size_t i, const Eigen::Isometry3d& T) {
        Eigen::Isometry3d e = T;
        e.linear() = T.linear() * yaw;
        e.translation() += Eigen::Vector3d(0.0, 0.03 * std::sin(0.7 * i), 0.03 * std::cos(1.3 * i));
        return e;
      }));
  ASSERT_TRUE(ate.alignment_valid);
  // Positions on a line say nothing of the roll about it: not reported rather than a free draw.
  EXPECT_FALSE(ate.rotation_about_path_determined);
  EXPECT_EQ(ate.aligned.rotation_deg.count, 0u);
  EXPECT_EQ(ate.aligned.position_m.count, gt.size());
  EXPECT_LE(ate.aligned.position_m.rmse, ate.unaligned.position_m.rmse + kTolerance);
  // In the frames as given the rotation error is still the 0.5 degrees.
  EXPECT_NEAR(ate.unaligned.rotation_deg.rmse, 0.5, 1e-6);
}

TEST(EvalAte, AlternatingNoiseGivesHandComputedStatistics) {
  const Trajectory gt = test::make_curved_trajectory();
  const double noise_m = 0.1;
  const AbsoluteTrajectoryError ate = compute_absolute_trajectory_error(
      pair_with(gt, [&](std::size_t i, const Eigen::Isometry3d& T) {
        return translated(T, Eigen::Vector3d(0.0, 0.0, i % 2 == 0 ? noise_m : -noise_m));
      }));
  EXPECT_NEAR(ate.unaligned.position_m.rmse, noise_m, kTolerance);
  EXPECT_NEAR(ate.unaligned.position_m.mean, noise_m, kTolerance);
  EXPECT_NEAR(ate.unaligned.position_m.median, noise_m, kTolerance);
  EXPECT_NEAR(ate.unaligned.position_m.max, noise_m, kTolerance);
  // The alignment minimises the squared error: it can only lower it.
  EXPECT_LE(ate.aligned.position_m.rmse, ate.unaligned.position_m.rmse + kTolerance);
}

TEST(EvalAte, RepeatingNoisePatternGivesHandComputedMedianAndMax) {
  const Trajectory gt = test::make_curved_trajectory(/*count=*/40);  // 10 repeats of 4
  const std::vector<double> pattern_m = {0.1, 0.2, 0.2, 0.5};
  const AbsoluteTrajectoryError ate = compute_absolute_trajectory_error(
      pair_with(gt, [&](std::size_t i, const Eigen::Isometry3d& T) {
        return translated(T, Eigen::Vector3d(0.0, 0.0, pattern_m[i % pattern_m.size()]));
      }));
  EXPECT_NEAR(ate.unaligned.position_m.mean, 0.25, kTolerance);
  EXPECT_NEAR(ate.unaligned.position_m.median, 0.2, kTolerance);
  EXPECT_NEAR(ate.unaligned.position_m.rmse, std::sqrt(0.085), kTolerance);
  EXPECT_NEAR(ate.unaligned.position_m.max, 0.5, kTolerance);
}

TEST(EvalAte, SeriesHasOneTimedSamplePerPose) {
  const Trajectory gt = test::make_curved_trajectory(/*count=*/5, /*dt_s=*/0.5);
  const AbsoluteTrajectoryError ate = compute_absolute_trajectory_error(
      pair_with(gt, [](std::size_t i, const Eigen::Isometry3d& T) {
        return translated(T, Eigen::Vector3d(0.1 * static_cast<double>(i), 0.0, 0.0));
      }));
  ASSERT_EQ(ate.unaligned.position_series_m.size(), 5u);
  ASSERT_EQ(ate.aligned.position_series_m.size(), 5u);
  EXPECT_DOUBLE_EQ(ate.unaligned.position_series_m[3].t, 1.5);
  EXPECT_NEAR(ate.unaligned.position_series_m[3].error, 0.3, kTolerance);
}

TEST(EvalAte, TooFewPosesReportNoAlignment) {
  const Trajectory gt = test::make_curved_trajectory(/*count=*/kMinPosesForAlignment - 1);
  const AbsoluteTrajectoryError ate = compute_absolute_trajectory_error(
      pair_with(gt, [](std::size_t, const Eigen::Isometry3d& T) { return T; }));
  EXPECT_FALSE(ate.alignment_valid);
  EXPECT_EQ(ate.aligned.position_m.count, 0u);
  EXPECT_EQ(ate.unaligned.position_m.count, kMinPosesForAlignment - 1);
}

TEST(EvalAte, NoPairsGiveEmptyStatistics) {
  const AbsoluteTrajectoryError ate = compute_absolute_trajectory_error({});
  EXPECT_EQ(ate.unaligned.position_m.count, 0u);
  EXPECT_FALSE(ate.alignment_valid);
}

}  // namespace
}  // namespace deckloc::est
