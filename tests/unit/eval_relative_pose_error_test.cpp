#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "estimation/evaluation/relative_pose_error.hpp"
#include "eval_test_trajectories.hpp"

namespace deckloc::est {
namespace {

constexpr double kTolerance = 1e-9;
// 20 m at 0.5 m spacing: 41 poses, and a 10 m segment starts at each of the first 21.
constexpr double kLineLengthM = 20.0;
constexpr double kSpacingM = 0.5;
constexpr double kDtS = 0.1;
constexpr std::size_t kTenMetreSegments = 21;

template <typename EstimateOf>
std::vector<AssociatedPose> pair_with(const Trajectory& gt, EstimateOf estimate_of) {
  std::vector<AssociatedPose> pairs;
  for (const TimedPose& pose : gt) pairs.push_back({pose.t, pose.T, estimate_of(pose.T)});
  return pairs;
}

TEST(EvalRpe, StraightLineScaledByOnePercentDriftsOnePercent) {
  const Trajectory gt = test::make_straight_line(kLineLengthM, kSpacingM, kDtS);
  const RelativePoseError rpe =
      compute_relative_pose_error(pair_with(gt, [](const Eigen::Isometry3d& T) {
        Eigen::Isometry3d scaled = T;
        scaled.translation() *= 1.01;
        return scaled;
      }));
  EXPECT_NEAR(rpe.gt_path_length_m, kLineLengthM, kTolerance);
  ASSERT_EQ(rpe.per_length.size(), 1u);
  const SegmentLengthErrors& ten = rpe.per_length[0];
  EXPECT_DOUBLE_EQ(ten.segment_length_m, 10.0);
  EXPECT_EQ(ten.translation_percent.count, kTenMetreSegments);
  EXPECT_NEAR(ten.translation_percent.mean, 1.0, kTolerance);
  EXPECT_NEAR(ten.translation_percent.rmse, 1.0, kTolerance);
  EXPECT_NEAR(ten.translation_percent.max, 1.0, kTolerance);
  EXPECT_NEAR(ten.rotation_deg_per_m.max, 0.0, kTolerance);
  const std::optional<double> drift = mean_translation_percent(rpe, 10.0);
  ASSERT_TRUE(drift.has_value());
  EXPECT_NEAR(*drift, 1.0, kTolerance);
}

TEST(EvalRpe, ConstantYawRateErrorGivesThatRateInDegreesPerMetre) {
  const double yaw_error_deg_per_m = 0.5;
  const Trajectory gt = test::make_straight_line(kLineLengthM, kSpacingM, kDtS);
  const RelativePoseError rpe =
      compute_relative_pose_error(pair_with(gt, [&](const Eigen::Isometry3d& T) {
        Eigen::Isometry3d turned = T;
        const double yaw = yaw_error_deg_per_m * M_PI / 180.0 * T.translation().x();
        turned.linear() = rotation_from_rpy(0.0, 0.0, yaw);
        return turned;
      }));
  const SegmentLengthErrors& ten = rpe.per_length.at(0);
  EXPECT_EQ(ten.rotation_deg_per_m.count, kTenMetreSegments);
  EXPECT_NEAR(ten.rotation_deg_per_m.mean, yaw_error_deg_per_m, kTolerance);
  EXPECT_NEAR(ten.rotation_deg_per_m.max, yaw_error_deg_per_m, kTolerance);
}

TEST(EvalRpe, SegmentLongerThanPathFindsNoSegmentAndNoDrift) {
  const Trajectory gt = test::make_straight_line(kLineLengthM, kSpacingM, kDtS);
  RelativePoseErrorConfig config;
  config.segment_lengths_m = {5.0, 25.0};
  const RelativePoseError rpe = compute_relative_pose_error(
      pair_with(gt, [](const Eigen::Isometry3d& T) { return T; }), config);
  ASSERT_EQ(rpe.per_length.size(), 2u);
  EXPECT_DOUBLE_EQ(rpe.per_length[0].segment_length_m, 5.0);
  EXPECT_EQ(rpe.per_length[0].translation_percent.count, 31u);  // starts at 0 .. 15 m
  EXPECT_DOUBLE_EQ(rpe.per_length[1].segment_length_m, 25.0);
  EXPECT_EQ(rpe.per_length[1].translation_percent.count, 0u);
  EXPECT_EQ(rpe.per_length[1].rotation_deg_per_m.count, 0u);
  EXPECT_FALSE(mean_translation_percent(rpe, 25.0).has_value());
  EXPECT_FALSE(mean_translation_percent(rpe, 10.0).has_value());  // not evaluated
}

TEST(EvalRpe, NoPairsGiveNoSegments) {
  const RelativePoseError rpe = compute_relative_pose_error({});
  EXPECT_DOUBLE_EQ(rpe.gt_path_length_m, 0.0);
  EXPECT_EQ(rpe.per_length.at(0).translation_percent.count, 0u);
}

TEST(EvalRpe, StartStepSkipsStartPoses) {
  const Trajectory gt = test::make_straight_line(kLineLengthM, kSpacingM, kDtS);
  RelativePoseErrorConfig config;
  config.start_step = 5;  // starts at 0, 2.5, 5, 7.5, 10 m
  const RelativePoseError rpe = compute_relative_pose_error(
      pair_with(gt, [](const Eigen::Isometry3d& T) { return T; }), config);
  EXPECT_EQ(rpe.per_length.at(0).translation_percent.count, 5u);
  EXPECT_NEAR(rpe.per_length[0].translation_percent.max, 0.0, kTolerance);
}

TEST(EvalRpe, DividesByTheActualPathLengthWhenFramesOvershootTheSegment) {
  // 3 m spacing: the first pose at >= 10 m from the start is 12 m away. A 1 % scale error still
  // reads 1 %, not 1.2 %.
  const Trajectory gt = test::make_straight_line(/*length_m=*/24.0, /*spacing_m=*/3.0, kDtS);
  const RelativePoseError rpe =
      compute_relative_pose_error(pair_with(gt, [](const Eigen::Isometry3d& T) {
        Eigen::Isometry3d scaled = T;
        scaled.translation() *= 1.01;
        return scaled;
      }));
  EXPECT_EQ(rpe.per_length.at(0).translation_percent.count, 5u);
  EXPECT_NEAR(rpe.per_length[0].translation_percent.mean, 1.0, kTolerance);
}

TEST(EvalRpe, RejectsNonPositiveSegmentLengthAndZeroStep) {
  RelativePoseErrorConfig zero_length;
  zero_length.segment_lengths_m = {0.0};
  EXPECT_THROW(compute_relative_pose_error({}, zero_length), std::invalid_argument);
  RelativePoseErrorConfig zero_step;
  zero_step.start_step = 0;
  EXPECT_THROW(compute_relative_pose_error({}, zero_step), std::invalid_argument);
}

}  // namespace
}  // namespace deckloc::est
