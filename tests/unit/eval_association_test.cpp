#include <gtest/gtest.h>

#include <stdexcept>

#include "estimation/evaluation/association.hpp"
#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::est {
namespace {

constexpr double kTolerance = 1e-12;
const Eigen::Vector3d kOrigin = Eigen::Vector3d::Zero();  // Eigen does not zero by default

TimedPose pose_at(double t, const Eigen::Vector3d& position, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_rpy(0.0, 0.0, yaw);
  T.translation() = position;
  return {t, T};
}

TEST(EvalAssociation, ExactTimestampsAreMatchedAsNearest) {
  const Trajectory gt = {pose_at(0.0, {0, 0, 0}, 0.0), pose_at(0.1, {1, 0, 0}, 0.0)};
  const Trajectory est = {pose_at(0.0, {5, 0, 0}, 0.0), pose_at(0.1, {6, 0, 0}, 0.0)};
  const Association association = associate_by_time(gt, est);
  EXPECT_EQ(association.counts.matched_nearest, 2u);
  EXPECT_EQ(association.counts.matched_interpolated, 0u);
  ASSERT_EQ(association.pairs.size(), 2u);
  EXPECT_NEAR(association.pairs[1].gt_pose.translation().x(), 1.0, kTolerance);
  EXPECT_NEAR(association.pairs[1].est_pose.translation().x(), 6.0, kTolerance);
}

TEST(EvalAssociation, InterpolatesTranslationLinearlyAndRotationBySlerpAtMidpoint) {
  const Trajectory gt = {pose_at(1.0, {0, 0, 0}, 0.0), pose_at(1.1, {1, 2, -4}, M_PI / 2)};
  const Trajectory est = {pose_at(1.05, {0, 0, 0}, 0.0)};
  const Association association = associate_by_time(gt, est);
  ASSERT_EQ(association.counts.matched_interpolated, 1u);
  const Eigen::Isometry3d& gt_pose = association.pairs.at(0).gt_pose;
  EXPECT_TRUE(gt_pose.translation().isApprox(Eigen::Vector3d(0.5, 1.0, -2.0), kTolerance));
  EXPECT_NEAR(rpy_from_rotation(gt_pose.rotation()).z(), M_PI / 4, kTolerance);
  EXPECT_DOUBLE_EQ(association.pairs[0].t, 1.05);
}

TEST(EvalAssociation, InterpolatesAtQuarterPoint) {
  const Trajectory gt = {pose_at(0.0, {0, 0, 0}, 0.0), pose_at(0.2, {4, 0, 0}, 0.4)};
  const Trajectory est = {pose_at(0.05, {0, 0, 0}, 0.0)};
  const Association association = associate_by_time(gt, est);
  ASSERT_EQ(association.counts.matched_interpolated, 1u);
  EXPECT_NEAR(association.pairs[0].gt_pose.translation().x(), 1.0, kTolerance);
  EXPECT_NEAR(rpy_from_rotation(association.pairs[0].gt_pose.rotation()).z(), 0.1, kTolerance);
}

TEST(EvalAssociation, CountsEstimatePosesOutsideGtSpanAsUnmatched) {
  const Trajectory gt = {pose_at(1.0, {0, 0, 0}, 0.0), pose_at(1.1, {1, 0, 0}, 0.0),
                         pose_at(1.2, {2, 0, 0}, 0.0)};
  // 0.995 is within max_time_diff_s of the first gt pose but still before the span.
  const Trajectory est = {pose_at(0.5, kOrigin, 0.0), pose_at(0.995, kOrigin, 0.0),
                          pose_at(1.15, kOrigin, 0.0), pose_at(1.3, kOrigin, 0.0)};
  const Association association = associate_by_time(gt, est);
  EXPECT_EQ(association.counts.matched(), 1u);
  EXPECT_EQ(association.counts.unmatched_outside_gt_span, 3u);
  EXPECT_EQ(association.counts.unmatched(), 3u);
  EXPECT_EQ(association.pairs.size(), 1u);
}

TEST(EvalAssociation, AcrossLongGapFallsBackToNearestWithinTolerance) {
  AssociationConfig config;
  config.max_gap_s = 0.2;
  config.max_time_diff_s = 0.02;
  const Trajectory gt = {pose_at(0.0, {0, 0, 0}, 0.0), pose_at(1.0, {10, 0, 0}, 0.0)};
  const Trajectory est = {pose_at(0.01, kOrigin, 0.0), pose_at(0.5, kOrigin, 0.0),
                          pose_at(0.985, kOrigin, 0.0)};
  const Association association = associate_by_time(gt, est, config);
  EXPECT_EQ(association.counts.matched_nearest, 2u);
  EXPECT_EQ(association.counts.matched_interpolated, 0u);
  EXPECT_EQ(association.counts.unmatched_no_gt_within_tolerance, 1u);
  ASSERT_EQ(association.pairs.size(), 2u);
  EXPECT_NEAR(association.pairs[0].gt_pose.translation().x(), 0.0, kTolerance);
  EXPECT_NEAR(association.pairs[1].gt_pose.translation().x(), 10.0, kTolerance);
}

TEST(EvalAssociation, EmptyGroundTruthLeavesEveryPoseUnmatched) {
  const Association association = associate_by_time({}, {pose_at(0.0, kOrigin, 0.0)});
  EXPECT_EQ(association.counts.matched(), 0u);
  EXPECT_EQ(association.counts.unmatched_outside_gt_span, 1u);
}

TEST(EvalAssociation, RejectsTrajectoriesOutOfTimeOrder) {
  const Trajectory ordered = {pose_at(0.0, kOrigin, 0.0), pose_at(0.1, kOrigin, 0.0)};
  const Trajectory reversed = {pose_at(0.1, kOrigin, 0.0), pose_at(0.0, kOrigin, 0.0)};
  EXPECT_THROW(associate_by_time(reversed, ordered), std::invalid_argument);
  EXPECT_THROW(associate_by_time(ordered, reversed), std::invalid_argument);
}

}  // namespace
}  // namespace deckloc::est
