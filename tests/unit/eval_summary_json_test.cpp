#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "eval_test_trajectories.hpp"
#include "firmware_app/output/evaluation_json.hpp"
#include "firmware_app/output/trajectory_evaluation.hpp"

namespace deckloc::app {
namespace {

TEST(EvalSummary, PerfectEstimateHasZeroErrorsAndDefaultOptions) {
  const est::Trajectory gt = test::make_curved_trajectory(/*count=*/120);
  const EvaluationSummary summary = evaluate_trajectories(gt, gt);
  EXPECT_EQ(summary.gt_pose_count, gt.size());
  EXPECT_EQ(summary.association.matched(), gt.size());
  EXPECT_NEAR(summary.ate.unaligned.position_m.max, 0.0, 1e-12);
  ASSERT_EQ(summary.rpe.per_length.size(), 1u);
  EXPECT_GT(summary.rpe.per_length[0].translation_percent.count, 0u);
  ASSERT_TRUE(summary.drift_percent_per_10m.has_value());
  EXPECT_NEAR(*summary.drift_percent_per_10m, 0.0, 1e-9);

  const nlohmann::json json = to_json(summary);
  EXPECT_EQ(json["poses"]["estimate"], gt.size());
  EXPECT_EQ(json["association"]["max_time_diff_s"], 0.02);
  EXPECT_EQ(json["ate"]["alignment"]["method"], "umeyama_se3");
  EXPECT_EQ(json["ate"]["alignment"]["rotation_quaternion_xyzw"].size(), 4u);
  EXPECT_EQ(json["rpe"]["start_step"], 1);
}

TEST(EvalSummary, FiguresWithoutDataAreNullInJson) {
  const est::Trajectory gt = test::make_curved_trajectory(/*count=*/10);
  est::Trajectory later = gt;
  for (est::TimedPose& pose : later) pose.t += 100.0;
  const EvaluationSummary summary = evaluate_trajectories(gt, later);
  EXPECT_EQ(summary.association.unmatched_outside_gt_span, later.size());

  const nlohmann::json json = to_json(summary);
  EXPECT_EQ(json["association"]["matched"], 0);
  EXPECT_EQ(json["ate"]["unaligned"]["count"], 0);
  EXPECT_TRUE(json["ate"]["unaligned"]["rmse_m"].is_null());
  EXPECT_TRUE(json["ate"]["unaligned"]["rotation_rmse_deg"].is_null());
  EXPECT_FALSE(json["ate"]["alignment"]["valid"].get<bool>());
  EXPECT_TRUE(json["ate"]["alignment"]["translation_m"].is_null());
  EXPECT_TRUE(json["rpe"]["segments"][0]["translation_percent"]["mean"].is_null());
  EXPECT_TRUE(json["drift_percent_per_10m"].is_null());
}

}  // namespace
}  // namespace deckloc::app
