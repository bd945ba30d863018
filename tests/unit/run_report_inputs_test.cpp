// The CSV readers behind report.html: quoting, bad lines named and skipped, extrinsic columns by name.
#include "firmware_app/output/run_report_inputs.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "temp_dir.hpp"

namespace deckloc::app::report {
namespace {

TEST(RunReportInputs, SplitsQuotedFields) {
  std::vector<std::string> f;
  ASSERT_TRUE(split_csv_line("1.0,lidar,weak,\"a, \"\"b\"\"\"", f));
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[3], "a, \"b\"");
  EXPECT_FALSE(split_csv_line("1,\"open", f));
  ASSERT_TRUE(split_csv_line("a,,", f));
  EXPECT_EQ(f.size(), 3u);
}

TEST(RunReportInputs, MissingFileIsAbsentNotAProblem) {
  test::TempDir dir;
  const auto health = read_health_csv((dir / "health.csv").string());
  EXPECT_FALSE(health.present);
  EXPECT_TRUE(health.problems.empty());
}

TEST(RunReportInputs, WrongHeaderIsNamed) {
  test::TempDir dir;
  std::ofstream(dir / "timing.csv") << "task,wall\nfusion,1\n";
  const auto timing = read_timing_csv((dir / "timing.csv").string());
  EXPECT_TRUE(timing.present);
  EXPECT_TRUE(timing.rows.empty());
  ASSERT_EQ(timing.problems.size(), 1u);
  EXPECT_NE(timing.problems[0].find("timing.csv:1: unexpected header"), std::string::npos);
}

TEST(RunReportInputs, ExtrinsicColumnsAreFoundByName) {
  test::TempDir dir;
  std::ofstream(dir / "extrinsic.csv")
      << "stamp_s,status,qw,qx,qy,qz,tx,ty,tz,true_tx,true_ty,true_tz,true_qx,true_qy,true_qz,true_qw\n"
      << "1.5,ok,1,0,0,0,0.1,0.2,0.3,0.1,0.2,0.25,0,0,0,1\n"
      << "2.5,ok,0,0,0,0,0.1,0.2,0.3,0.1,0.2,0.25,0,0,0,1\n";
  const auto e = read_extrinsic_csv((dir / "extrinsic.csv").string());
  ASSERT_EQ(e.rows.size(), 1u);
  EXPECT_DOUBLE_EQ(e.rows[0].stamp_s, 1.5);
  EXPECT_DOUBLE_EQ(e.rows[0].estimate.translation().z(), 0.3);
  ASSERT_TRUE(e.rows[0].truth.has_value());
  EXPECT_DOUBLE_EQ(e.rows[0].truth->translation().z(), 0.25);
  ASSERT_EQ(e.problems.size(), 1u);
  EXPECT_NE(e.problems[0].find("extrinsic.csv:3: quaternion of zero norm"), std::string::npos);
}

TEST(RunReportInputs, ExtrinsicStatusAndChangesAreReadWhenPresent) {
  test::TempDir dir;
  std::ofstream(dir / "extrinsic.csv") << "stamp_s,tx,ty,tz,qx,qy,qz,qw,status,changes_detected\n"
                                       << "1,0,0,0,0,0,0,1,converging,0\n"
                                       << "2,0,0,0,0,0,0,1,tracking_change,1\n"
                                       << "3,0,0,0,0,0,0,1,tracking_change,-1\n";
  const auto e = read_extrinsic_csv((dir / "extrinsic.csv").string());
  ASSERT_EQ(e.rows.size(), 2u);
  EXPECT_EQ(e.rows[0].status, "converging");
  EXPECT_EQ(e.rows[1].status, "tracking_change");
  ASSERT_TRUE(e.rows[1].changes_detected.has_value());
  EXPECT_EQ(*e.rows[1].changes_detected, 1);
  ASSERT_EQ(e.problems.size(), 1u);
  EXPECT_NE(e.problems[0].find("extrinsic.csv:4: changes_detected is not a count"),
            std::string::npos);
  // A file without the columns: no status, no count.
  std::ofstream(dir / "bare.csv") << "stamp_s,tx,ty,tz,qx,qy,qz,qw\n1,0,0,0,0,0,0,1\n";
  const auto b = read_extrinsic_csv((dir / "bare.csv").string());
  ASSERT_EQ(b.rows.size(), 1u);
  EXPECT_TRUE(b.rows[0].status.empty());
  EXPECT_FALSE(b.rows[0].changes_detected.has_value());
}

TEST(RunReportInputs, ExtrinsicWithoutPoseColumnsIsAProblem) {
  test::TempDir dir;
  std::ofstream(dir / "extrinsic.csv") << "stamp_s,tx\n1,2\n";
  const auto e = read_extrinsic_csv((dir / "extrinsic.csv").string());
  EXPECT_TRUE(e.rows.empty());
  ASSERT_EQ(e.problems.size(), 1u);
  EXPECT_NE(e.problems[0].find("header lacks"), std::string::npos);
}

TEST(RunReportInputs, FusionAccountIsReadFromMetricsJson) {
  test::TempDir dir;
  std::ofstream(dir / "metrics.json")
      << R"({"fusion": {"nodes": 12, "coasted_nodes": 1, "sensors": {)"
      << R"("camera": {"excluded_nodes": 3, "verdict_nodes": {"used": 9, "own_health": 3}},)"
      << R"("lidar": {"excluded_nodes": 0, "verdict_nodes": {"used": 12}}}}})";
  const FusionAccount f = read_fusion_account((dir / "metrics.json").string());
  ASSERT_TRUE(f.present);
  EXPECT_TRUE(f.problems.empty());
  EXPECT_EQ(f.nodes, 12u);
  EXPECT_EQ(f.coasted_nodes, 1u);
  ASSERT_EQ(f.verdicts.size(), 3u);
  EXPECT_EQ(f.verdicts[0].sensor, "camera");
  EXPECT_EQ(f.verdicts[0].verdict, "own_health");  // keys in the file's (sorted) order
  EXPECT_EQ(f.verdicts[0].nodes, 3u);
  EXPECT_EQ(f.verdicts[2].sensor, "lidar");
}

TEST(RunReportInputs, FusionAccountAbsentOrUnreadable) {
  test::TempDir dir;
  EXPECT_FALSE(read_fusion_account((dir / "metrics.json").string()).present);  // no file
  std::ofstream(dir / "metrics.json") << R"({"tasks": []})";
  const FusionAccount none = read_fusion_account((dir / "metrics.json").string());
  EXPECT_FALSE(none.present);  // a run without fusion
  EXPECT_TRUE(none.problems.empty());
  std::ofstream(dir / "metrics.json") << R"({"fusion": {"nodes": "many"}})";
  const FusionAccount bad = read_fusion_account((dir / "metrics.json").string());
  EXPECT_FALSE(bad.present);
  ASSERT_EQ(bad.problems.size(), 1u);
  EXPECT_NE(bad.problems[0].find("metrics.json: fusion section unreadable"), std::string::npos) << bad.problems[0];
}

}  // namespace
}  // namespace deckloc::app::report
