#include "firmware_app/commands/eval_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "eval_test_trajectories.hpp"
#include "firmware_app/output/pose_uncertainty_csv.hpp"
#include "firmware_app/output/tum_trajectory_io.hpp"

namespace deckloc::app {
namespace {

using EvalCommand = test::ScratchFileTest;  // removes the test's files

// The printed precision of positions bounds how well numbers survive the TUM files.
constexpr double kFileTolerance = 1e-5;

struct CommandResult {
  int exit_code;
  std::string out;
  std::string err;
};

CommandResult run(const std::vector<std::string>& args) {
  std::ostringstream out;
  std::ostringstream err;
  const int exit_code = run_eval_command(args, out, err);
  return {exit_code, out.str(), err.str()};
}

// Ground truth: 20 m straight along x at 0.5 m per 0.1 s (41 poses). Estimate: the same
// scaled by 1.01 and shifted 0.25 m to port, so every figure has a hand-computable value.
struct ScaledLineFiles {
  std::string gt_path = test::scratch_path("gt.tum");
  std::string est_path = test::scratch_path("est.tum");

  ScaledLineFiles() {
    const est::Trajectory gt = test::make_straight_line(20.0, 0.5, 0.1);
    est::Trajectory estimate = gt;
    for (est::TimedPose& pose : estimate) {
      pose.T.translation().x() *= 1.01;
      pose.T.translation().y() += 0.25;
    }
    write_tum_trajectory(gt_path, gt);
    write_tum_trajectory(est_path, estimate);
  }
};

nlohmann::json read_json_file(const std::string& path) {
  std::ifstream file(path);
  return nlohmann::json::parse(file);
}

TEST_F(EvalCommand, UnknownFlagIsAUsageError) {
  const CommandResult result = run({"--gt", "a.tum", "--est", "b.tum", "--bogus"});
  EXPECT_EQ(result.exit_code, kEvalExitUsage);
  EXPECT_NE(result.err.find("unknown argument '--bogus'"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("usage: deckloc eval"), std::string::npos) << result.err;
  EXPECT_TRUE(result.out.empty());
}

TEST_F(EvalCommand, MissingValueIsAUsageError) {
  const CommandResult result = run({"--gt", "a.tum", "--est"});
  EXPECT_EQ(result.exit_code, kEvalExitUsage);
  EXPECT_NE(result.err.find("--est needs a value"), std::string::npos) << result.err;
}

TEST_F(EvalCommand, MissingRequiredFlagIsAUsageError) {
  const CommandResult result = run({"--gt", "a.tum"});
  EXPECT_EQ(result.exit_code, kEvalExitUsage);
  EXPECT_NE(result.err.find("--est FILE is required"), std::string::npos) << result.err;
}

TEST_F(EvalCommand, BadNumbersAndFormatAreUsageErrors) {
  const std::vector<std::string> base = {"--gt", "a.tum", "--est", "b.tum"};
  for (const std::vector<std::string>& extra :
       std::vector<std::vector<std::string>>{{"--segment-length", "ten"},
                                             {"--segment-length", "0"},
                                             {"--segment-length", "-5"},
                                             {"--max-time-diff", "-0.1"},
                                             {"--max-time-diff", "0.02s"},
                                             {"--format", "xml"}}) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    const CommandResult result = run(args);
    EXPECT_EQ(result.exit_code, kEvalExitUsage) << extra[0] << " " << extra[1];
    EXPECT_NE(result.err.find(extra[0]), std::string::npos) << result.err;
  }
}

TEST_F(EvalCommand, HelpPrintsUsageAndSucceeds) {
  const CommandResult result = run({"--help"});
  EXPECT_EQ(result.exit_code, kEvalExitOk);
  EXPECT_NE(result.out.find("--segment-length M"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("(default 10)"), std::string::npos) << result.out;
}

TEST_F(EvalCommand, MissingFileFailsNamingTheFile) {
  const ScaledLineFiles files;
  const std::string missing = test::scratch_path("missing.tum");
  const CommandResult result = run({"--gt", files.gt_path, "--est", missing});
  EXPECT_EQ(result.exit_code, kEvalExitFailure);
  EXPECT_NE(result.err.find(missing), std::string::npos) << result.err;
}

TEST_F(EvalCommand, MalformedFileFailsNamingFileAndLine) {
  const ScaledLineFiles files;
  const std::string bad = test::scratch_path("bad.tum");
  std::ofstream(bad) << "0 0 0 0 0 0 1\n";
  const CommandResult result = run({"--gt", bad, "--est", files.est_path});
  EXPECT_EQ(result.exit_code, kEvalExitFailure);
  EXPECT_NE(result.err.find(bad + ":1:"), std::string::npos) << result.err;
}

TEST_F(EvalCommand, UnwritableJsonFileFailsNamingIt) {
  const ScaledLineFiles files;
  const std::string json_path = test::scratch_path("no_such_dir/eval.json");
  const CommandResult result =
      run({"--gt", files.gt_path, "--est", files.est_path, "--json", json_path});
  EXPECT_EQ(result.exit_code, kEvalExitFailure);
  EXPECT_NE(result.err.find(json_path), std::string::npos) << result.err;
}

TEST_F(EvalCommand, NoTimeOverlapFailsAfterReportingIt) {
  const ScaledLineFiles files;
  const std::string later = test::scratch_path("later.tum");
  write_tum_trajectory(later, {{100.0, Eigen::Isometry3d::Identity()}});
  const CommandResult result = run({"--gt", files.gt_path, "--est", later});
  EXPECT_EQ(result.exit_code, kEvalExitFailure);
  EXPECT_NE(result.out.find("0 matched"), std::string::npos) << result.out;
  EXPECT_NE(result.err.find("no estimate pose matched"), std::string::npos) << result.err;
}

TEST_F(EvalCommand, GoodRunPrintsTableAndWritesJsonWithHandComputedFigures) {
  const ScaledLineFiles files;
  const std::string json_path = test::scratch_path("eval.json");
  const CommandResult result =
      run({"--gt", files.gt_path, "--est", files.est_path, "--json", json_path});
  ASSERT_EQ(result.exit_code, kEvalExitOk) << result.err;
  EXPECT_TRUE(result.err.empty()) << result.err;

  // Unaligned error at x: sqrt((0.01 x)^2 + 0.25^2); mean of x^2 over 0, 0.5 .. 20 is 135.
  const double unaligned_rmse = std::sqrt(1e-4 * 135.0 + 0.0625);
  const double unaligned_max = std::sqrt(1e-4 * 400.0 + 0.0625);
  // Aligned: only the scale error about the centroid (x = 10) remains; mean (x - 10)^2 is 35.
  const double aligned_rmse = 0.01 * std::sqrt(35.0);

  // Both files carry the same timestamps: every pose is an exact hit.
  EXPECT_NE(result.out.find("41 matched (0 interpolated, 41 nearest), 0 unmatched"),
            std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("0.2757"), std::string::npos) << result.out;  // unaligned RMSE
  EXPECT_NE(result.out.find("0.3202"), std::string::npos) << result.out;  // unaligned max
  EXPECT_NE(result.out.find("0.0592"), std::string::npos) << result.out;  // aligned RMSE
  EXPECT_NE(result.out.find("Drift per 10.0 m: 1.000 %"), std::string::npos) << result.out;

  const nlohmann::json json = read_json_file(json_path);
  EXPECT_EQ(json["inputs"]["ground_truth"], files.gt_path);
  EXPECT_EQ(json["association"]["matched"], 41);
  EXPECT_EQ(json["association"]["unmatched"], 0);
  EXPECT_NEAR(json["ate"]["unaligned"]["rmse_m"].get<double>(), unaligned_rmse, kFileTolerance);
  EXPECT_NEAR(json["ate"]["unaligned"]["max_m"].get<double>(), unaligned_max, kFileTolerance);
  EXPECT_NEAR(json["ate"]["aligned"]["rmse_m"].get<double>(), aligned_rmse, kFileTolerance);
  EXPECT_TRUE(json["ate"]["alignment"]["valid"].get<bool>());
  // A straight line: the alignment's rotation about it is free, so no aligned rotation error.
  EXPECT_FALSE(json["ate"]["alignment"]["rotation_about_path_determined"].get<bool>());
  EXPECT_TRUE(json["ate"]["aligned"]["rotation_rmse_deg"].is_null());
  EXPECT_NE(result.out.find("Aligned rotation error: n/a (the path is too straight"), std::string::npos) << result.out;
  const nlohmann::json& segment = json["rpe"]["segments"].at(0);
  EXPECT_EQ(segment["length_m"], 10.0);
  EXPECT_EQ(segment["count"], 21);
  EXPECT_NEAR(segment["translation_percent"]["mean"].get<double>(), 1.0, kFileTolerance);
  EXPECT_NEAR(segment["translation_percent"]["max"].get<double>(), 1.0, kFileTolerance);
  EXPECT_NEAR(segment["rotation_deg_per_m"]["mean"].get<double>(), 0.0, kFileTolerance);
  EXPECT_NEAR(json["drift_percent_per_10m"].get<double>(), 1.0, kFileTolerance);
}

TEST_F(EvalCommand, AReportedUncertaintyIsJudgedAgainstTheUnalignedError) {
  const ScaledLineFiles files;
  // Every pose reported with 0.5 m sigma in x and y: the error (0.01 x, 0.25) gives NEES
  // ((0.01 x)^2 + 0.0625) / 0.25, a mean of (0.0135 + 0.0625) / 0.25 = 0.304 over the 41 poses.
  const std::string path = test::scratch_path("fused_uncertainty.csv");
  {
    PoseUncertaintyCsvWriter w(path);
    PoseQuality q;
    q.known = true;
    q.position_covariance = {0.25, 0.0, 0.0, 0.25, 0.0, 0.01};
    q.yaw_variance = 1e-4;
    for (int i = 0; i <= 40; ++i) w.append(from_seconds(0.1 * i), q);
    w.close();
  }
  const CommandResult result =
      run({"--gt", files.gt_path, "--est", files.est_path, "--uncertainty", path});
  ASSERT_EQ(result.exit_code, kEvalExitOk) << result.err;
  EXPECT_NE(
      result.out.find(
          "41 poses: horizontal NEES 0.304, 100.000 % inside the 95 % ellipse, heading NEES 0.000"),
      std::string::npos)
      << result.out;
  const CommandResult json = run(
      {"--format", "json", "--gt", files.gt_path, "--est", files.est_path, "--uncertainty", path});
  ASSERT_EQ(json.exit_code, kEvalExitOk) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_NEAR(j["covariance_consistency"]["mean_horizontal_nees"].get<double>(),
              (0.0135 + 0.0625) / 0.25, 1e-4);
  EXPECT_EQ(j["covariance_consistency"]["samples"], 41);
  EXPECT_EQ(j["inputs"]["uncertainty"], path);
  // Without --uncertainty there is no such section; a damaged file fails naming it.
  EXPECT_FALSE(nlohmann::json::parse(
                   run({"--format", "json", "--gt", files.gt_path, "--est", files.est_path}).out)
                   .contains("covariance_consistency"));
  std::ofstream(test::scratch_path("bad.csv")) << "not a header\n";
  const CommandResult bad = run({"--gt", files.gt_path, "--est", files.est_path, "--uncertainty",
                                 test::scratch_path("bad.csv")});
  EXPECT_EQ(bad.exit_code, kEvalExitFailure);
  EXPECT_NE(bad.err.find("bad.csv:1: expected the header"), std::string::npos) << bad.err;
}

TEST_F(EvalCommand, JsonFormatPrintsTheJson) {
  const ScaledLineFiles files;
  const CommandResult result =
      run({"--format", "json", "--gt", files.gt_path, "--est", files.est_path});
  ASSERT_EQ(result.exit_code, kEvalExitOk) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["association"]["matched"], 41);
  EXPECT_EQ(json["inputs"]["estimate"], files.est_path);
}

TEST_F(EvalCommand, SegmentLengthsReplaceTheDefaultAndTooLongOnesReportNoSegment) {
  const ScaledLineFiles files;
  const CommandResult result = run({"--gt", files.gt_path, "--est", files.est_path, "--format",
                                    "json", "--segment-length", "5", "--segment-length", "50"});
  ASSERT_EQ(result.exit_code, kEvalExitOk) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  const nlohmann::json& segments = json["rpe"]["segments"];
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0]["length_m"], 5.0);
  EXPECT_EQ(segments[0]["count"], 31);
  EXPECT_EQ(segments[1]["length_m"], 50.0);
  EXPECT_EQ(segments[1]["count"], 0);
  EXPECT_TRUE(segments[1]["translation_percent"]["mean"].is_null());
  EXPECT_TRUE(json["drift_percent_per_10m"].is_null());  // 10 m was not asked for
}

TEST_F(EvalCommand, TableSaysWhenThePathIsShorterThanTheSegment) {
  const ScaledLineFiles files;
  const CommandResult result =
      run({"--gt", files.gt_path, "--est", files.est_path, "--segment-length", "50"});
  ASSERT_EQ(result.exit_code, kEvalExitOk) << result.err;
  EXPECT_NE(result.out.find("no segment: ground-truth path is only 20.0000 m"), std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("Drift per 10.0 m: n/a"), std::string::npos) << result.out;
}

TEST_F(EvalCommand, MaxTimeDiffControlsNearestAssociation) {
  const std::string gt_path = test::scratch_path("sparse_gt.tum");
  const std::string est_path = test::scratch_path("offset_est.tum");
  // gt 1 s apart (too far to interpolate); the estimate 0.05 s after each gt pose.
  write_tum_trajectory(gt_path, test::make_straight_line(3.0, 1.0, 1.0));
  write_tum_trajectory(
      est_path, {{0.05, Eigen::Isometry3d::Identity()}, {1.05, Eigen::Isometry3d::Identity()}});
  const nlohmann::json strict =
      nlohmann::json::parse(run({"--gt", gt_path, "--est", est_path, "--format", "json"}).out);
  EXPECT_EQ(strict["association"]["unmatched_no_gt_within_tolerance"], 2);
  const nlohmann::json loose = nlohmann::json::parse(
      run({"--gt", gt_path, "--est", est_path, "--format", "json", "--max-time-diff", "0.1"}).out);
  EXPECT_EQ(loose["association"]["matched_nearest"], 2);
}

}  // namespace
}  // namespace deckloc::app
