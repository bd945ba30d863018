// report.html building: escaping, empty inputs, a drawn section per input, atomic writing.
#include "firmware_app/output/run_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "firmware_app/output/run_report_sections.hpp"
#include "firmware_app/output/run_report_svg.hpp"
#include "temp_dir.hpp"

namespace deckloc::app {
namespace {

const char* const kSections[] = {"top-view",    "error",   "uncertainty", "health",
                                 "calibration", "overlay", "timing"};

// The text of <section id="ID"> ... </section>, empty when there is none.
std::string section_of(const std::string& html, const std::string& id) {
  const std::size_t begin = html.find("<section id=\"" + id + "\">");
  if (begin == std::string::npos) return {};
  const std::size_t end = html.find("</section>", begin);
  return html.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t i = text.find(what); i != std::string::npos; i = text.find(what, i + 1)) ++n;
  return n;
}

est::Trajectory circle_path(double radius, double offset_x, double noise) {
  est::Trajectory t;
  for (int i = 0; i <= 100; ++i) {
    const double a = 0.02 * i;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(offset_x + radius * std::cos(a) + noise * std::sin(7 * a),
                                      radius * std::sin(a), 0.0);
    T.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.push_back({0.1 * i, T});
  }
  return t;
}

// A 1x1 PNG's signature and a few bytes: enough for the report, which only checks the signature.
const std::string kPngBytes = std::string("\x89PNG\r\n\x1a\n", 8) + "IHDRdata";

RunReportInputs full_inputs() {
  RunReportInputs in;
  in.run_dir = "synthetic";
  in.ground_truth = {"groundtruth.tum", "ground truth", "#000", "", "", true, {}, circle_path(20, 0, 0)};
  in.estimates.push_back({"fused.tum",
                          "fused",
                          "#d62728",
                          "fusion",
                          "",
                          true,
                          {},
                          circle_path(20, 0.03, 0.0)});  // 3 cm off along x everywhere
  in.fused_uncertainty_present = true;
  for (const est::TimedPose& p : in.estimates[0].poses) {
    est::ReportedPoseUncertainty u;
    u.t = p.t;
    u.horizontal_covariance = Eigen::Matrix2d::Identity() * 0.0004;  // 2 cm 1-sigma
    u.yaw_variance = 1e-6;
    in.fused_uncertainty.push_back(u);
  }
  in.estimates.push_back({"vo.tum", "visual", "#1f77b4", "visual_odometry", "camera", true, {},
                          circle_path(20, 5, 0.05)});
  in.estimates.push_back({"lo.tum", "lidar", "#2ca02c", "lidar_odometry", "lidar", true, {},
                          circle_path(20, -3, 0.02)});
  in.health.present = true;
  in.health.rows = {{0.0, "camera", "ok", "first frame"},
                    {0.0, "visual_odometry", "ok", ""},
                    {4.0, "visual_odometry", "lost", "too few matches"},
                    {6.0, "visual_odometry", "ok", "re-initialised"},
                    {10.0, "camera", "ended", "end of input"}};
  in.timing.present = true;
  for (int i = 0; i < 50; ++i) {
    in.timing.rows.push_back({"lidar_odometry", 0.1 * i, 20.0 + i % 7, 18.0 + i % 5, i == 3});
    in.timing.rows.push_back({"visual_odometry", 0.1 * i, 8.0 + i % 3, 7.5, false});
  }
  in.extrinsic.present = true;
  for (int i = 0; i < 10; ++i) {
    report::ExtrinsicRow r;
    r.stamp_s = i;
    r.estimate.translation() = Eigen::Vector3d(0.1 + 0.01 / (i + 1), -0.05, 0.2);
    r.truth = Eigen::Isometry3d::Identity();
    r.truth->translation() = Eigen::Vector3d(0.1, -0.05, 0.2);
    in.extrinsic.rows.push_back(r);
  }
  in.overlay_present = true;
  in.overlay_png = kPngBytes;
  in.fusion.present = true;
  in.fusion.nodes = 100;
  in.fusion.coasted_nodes = 2;
  in.fusion.verdicts = {{"camera", "used", 80}, {"camera", "own_health", 20}, {"lidar", "used", 100}};
  return in;
}

TEST(RunReport, TheUncertaintySectionDrawsTheFusedErrorAndItsReported95PercentRadius) {
  RunReportInputs in = full_inputs();  // fused 3 cm off everywhere, reported with 2 cm 1-sigma
  const std::string s = section_of(build_run_report_html(in), "uncertainty");
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(count_of(s, "<polyline class=\"data\""), 2u);  // the error and the radius
  // NEES (0.03 / 0.02)^2 = 2.25 on each of the 101 poses; the radius sqrt(5.99) x 2 cm = 4.9 cm.
  EXPECT_NE(s.find("101 poses: mean horizontal NEES 2.250"), std::string::npos) << s;
  EXPECT_NE(s.find("100.0 % inside the 95 % ellipse"), std::string::npos) << s;
  // A file that could not be read is shown as a problem, and nothing is judged.
  in.fused_uncertainty.clear();
  in.fused_uncertainty_problem = "fused_uncertainty.csv:3: corr_xy outside [-1, 1]: '...'";
  const std::string bad = section_of(build_run_report_html(in), "uncertainty");
  EXPECT_NE(bad.find("corr_xy outside"), std::string::npos) << bad;
  EXPECT_NE(bad.find("class=\"absent\""), std::string::npos) << bad;
}

TEST(RunReportSvg, EscapesMarkupInText) {
  EXPECT_EQ(report::escape_xml("a<b>&\"c\"'d'"), "a&lt;b&gt;&amp;&quot;c&quot;&#39;d&#39;");
}

TEST(RunReportSvg, NiceTicksCoverTheRangeWithRoundSteps) {
  const std::vector<double> ticks = report::nice_ticks(-0.3, 9.7, 5);
  ASSERT_EQ(ticks.size(), 5u);
  EXPECT_DOUBLE_EQ(ticks.front(), 0.0);
  EXPECT_DOUBLE_EQ(ticks.back(), 8.0);
  EXPECT_TRUE(report::nice_ticks(1.0, 1.0, 5).empty());
}

TEST(RunReportSvg, Base64MatchesTheRfcVectors) {
  EXPECT_EQ(report::base64_encode(""), "");
  EXPECT_EQ(report::base64_encode("f"), "Zg==");
  EXPECT_EQ(report::base64_encode("fo"), "Zm8=");
  EXPECT_EQ(report::base64_encode("foo"), "Zm9v");
  EXPECT_EQ(report::base64_encode("foobar"), "Zm9vYmFy");
}

TEST(RunReport, HealthIntervalsRunToTheNextRowOfTheirSource) {
  const std::vector<report::HealthRow> rows{{0.0, "lidar", "ok", ""},
                                            {1.0, "camera", "ok", ""},
                                            {2.5, "lidar", "degenerate", "along x"},
                                            {3.0, "lidar", "ok", ""}};
  const auto intervals = report::health_intervals(rows, 10.0);
  ASSERT_EQ(intervals.size(), 4u);
  EXPECT_DOUBLE_EQ(intervals[0].t1_s, 2.5);
  EXPECT_DOUBLE_EQ(intervals[1].t1_s, 10.0);  // camera's only row lasts to the end
  EXPECT_EQ(intervals[2].state, "degenerate");
  EXPECT_DOUBLE_EQ(intervals[2].t0_s, 2.5);
  EXPECT_DOUBLE_EQ(intervals[2].t1_s, 3.0);
  EXPECT_DOUBLE_EQ(intervals[3].t1_s, 10.0);
}

TEST(RunReport, EmptyInputsGiveEverySectionSayingWhatIsAbsent) {
  RunReportInputs in;
  in.run_dir = "empty";
  const std::string html = build_run_report_html(in);
  for (const char* id : kSections) {
    const std::string s = section_of(html, id);
    ASSERT_FALSE(s.empty()) << id;
    EXPECT_NE(s.find("class=\"absent\""), std::string::npos) << id;
    EXPECT_EQ(s.find("class=\"data\""), std::string::npos) << id << " drew data from nothing";
  }
  EXPECT_NE(section_of(html, "calibration").find("no calibration estimate"), std::string::npos);
}

TEST(RunReport, EverySectionDrawsItsInput) {
  const std::string html = build_run_report_html(full_inputs());
  for (const char* id : kSections) {
    const std::string s = section_of(html, id);
    ASSERT_FALSE(s.empty()) << id;
    EXPECT_GT(count_of(s, "class=\"data\""), 0u) << id;
    EXPECT_EQ(s.find("class=\"absent\""), std::string::npos) << id;
  }
  // Two estimates and the ground truth in the top view, plus the lost stretch of the visual one.
  EXPECT_GE(count_of(section_of(html, "top-view"), "<polyline class=\"data\""), 4u);
  EXPECT_NE(section_of(html, "top-view").find("not ok: lost"), std::string::npos);
  // Fusion's verdicts from metrics.json, under the timeline.
  EXPECT_NE(section_of(html, "health").find("<tr><td>camera</td><td>own_health</td><td>20</td></tr>"), std::string::npos);
  EXPECT_NE(section_of(html, "health").find("100 nodes (2 coasted"), std::string::npos);
  // A histogram (wall and CPU outlines) per task.
  EXPECT_NE(section_of(html, "timing").find("lidar_odometry</b>: 50 activations, 1 deadline slips"),
            std::string::npos);
  EXPECT_EQ(count_of(section_of(html, "timing"), "<figure"), 2u);
  EXPECT_NE(section_of(html, "overlay").find("data:image/png;base64," +
                                             report::base64_encode(kPngBytes)),
            std::string::npos);
  // No script and nothing fetched: the only URL-like text is the SVG namespace.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href="), std::string::npos);
}

TEST(RunReport, AlignsEstimatesLikeTheAccuracySummary) {
  // vo is the ground truth shifted 5 m in x (and a small wiggle): after alignment its error is
  // the wiggle, centimetres, not the 5 m offset.
  const RunReportInputs in = full_inputs();
  const auto estimates = report::evaluate_for_report(in);
  ASSERT_EQ(estimates.size(), 3u);
  ASSERT_TRUE(estimates[1].summary.has_value());
  EXPECT_TRUE(estimates[1].aligned);
  EXPECT_LT(estimates[1].summary->ate.aligned.position_m.max, 0.1);
  EXPECT_NEAR(estimates[1].poses.front().T.translation().x(), 20.0, 0.1);
  // fused.tum is judged with its reported uncertainty, the odometries without one.
  ASSERT_TRUE(estimates[0].summary.has_value());
  EXPECT_TRUE(estimates[0].summary->covariance_consistency.has_value());
  EXPECT_FALSE(estimates[1].summary->covariance_consistency.has_value());
  RunReportInputs no_fusion = full_inputs();
  no_fusion.estimates[0] = {"fused.tum", "fused", "#d62728", "fusion", "", false, {}, {}};
  EXPECT_FALSE(report::evaluate_for_report(no_fusion)[0].summary.has_value());  // fused.tum absent
}

TEST(RunReport, ReasonsAreEscapedInTooltipsAndTables) {
  RunReportInputs in = full_inputs();
  in.health.rows.push_back({7.0, "lidar", "error", "<script>alert(\"x\")</script> & 'y'"});
  const std::string html = build_run_report_html(in);
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  const std::string health = section_of(html, "health");
  EXPECT_NE(health.find("&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; &#39;y&#39;"),
            std::string::npos);
  EXPECT_NE(health.find("<title>lidar: error from 7.000 s"), std::string::npos);
}

TEST(RunReport, CalibrationWithoutTruthDrawsTheEstimateOnly) {
  RunReportInputs in = full_inputs();
  for (auto& r : in.extrinsic.rows) r.truth.reset();
  const std::string s = section_of(build_run_report_html(in), "calibration");
  EXPECT_NE(s.find("carries no truth columns"), std::string::npos);
  EXPECT_EQ(s.find("stroke-dasharray"), s.find("stroke-dasharray=\"6 4\"/>"))
      << "only the legend's dashed truth swatches may be dashed";
  EXPECT_EQ(count_of(s, "<polyline class=\"data\""), 6u);  // 3 translation + 3 rotation
}

TEST(RunReport, InputProblemsAreShownInTheirSection) {
  RunReportInputs in = full_inputs();
  in.timing.problems.push_back("timing.csv:7: expected 5 fields, found 3: 'a,b,c'");
  in.overlay_png.clear();
  in.overlay_problem = "overlay.png: not a PNG file (bad signature), not embedded";
  const std::string html = build_run_report_html(in);
  EXPECT_NE(section_of(html, "timing").find("timing.csv:7: expected 5 fields"), std::string::npos);
  EXPECT_NE(section_of(html, "overlay").find("not a PNG file"), std::string::npos);
  EXPECT_EQ(section_of(html, "overlay").find("<img"), std::string::npos);
}

TEST(RunReport, WritesTheReportFromARunDirectoryAtomically) {
  test::TempDir dir;
  std::ofstream(dir / "groundtruth.tum") << "0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n2 2 1 0 0 0 0 1\n";
  std::ofstream(dir / "vo.tum") << "0 0 0 0 0 0 0 1\n1 1 0.1 0 0 0 0 1\nbroken line\n";
  std::ofstream(dir / "health.csv")
      << "stamp_s,sensor,state,reason\n0.0,camera,ok,\"fine, \"\"really\"\"\"\n1.5,camera,error\n";
  std::ofstream(dir / "timing.csv") << "task,data_stamp_s,wall_ms,cpu_ms,deadline_slip\n"
                                    << "fusion,0.1,1.5,1.2,0\nfusion,0.2,x,1.2,0\n";
  const RunReportResult result = write_run_report(dir.str());
  ASSERT_EQ(result.path, (dir / "report.html").string());
  EXPECT_FALSE(std::filesystem::exists(dir / "report.html.tmp"));
  std::ifstream file(result.path);
  std::stringstream text;
  text << file.rdbuf();
  const std::string html = text.str();
  for (const char* id : kSections) EXPECT_FALSE(section_of(html, id).empty()) << id;
  // Each bad line is named with its file and line, in the report and in the result.
  const std::string joined = [&] {
    std::string j;
    for (const auto& p : result.problems) j += p + "\n";
    return j;
  }();
  EXPECT_NE(joined.find("vo.tum:3"), std::string::npos) << joined;
  EXPECT_NE(joined.find("health.csv:3: expected 4 fields"), std::string::npos) << joined;
  EXPECT_NE(joined.find("timing.csv:3: wall_ms"), std::string::npos) << joined;
  EXPECT_NE(section_of(html, "health").find("health.csv:3"), std::string::npos);
  EXPECT_NE(section_of(html, "timing").find("timing.csv:3"), std::string::npos);
  EXPECT_NE(section_of(html, "top-view").find("vo.tum:3"), std::string::npos);
  // The good lines are drawn: the quoted reason survives the CSV quoting, escaped.
  EXPECT_NE(html.find("fine, &quot;really&quot;"), std::string::npos);
  EXPECT_NE(section_of(html, "timing").find("fusion</b>: 1 activations"), std::string::npos);
}

TEST(RunReport, UnwritableDirectoryIsAProblemNotACrash) {
  const RunReportResult result = write_run_report("/nonexistent/deckloc/run");
  EXPECT_TRUE(result.path.empty());
  ASSERT_FALSE(result.problems.empty());
  EXPECT_NE(result.problems.back().find("cannot write"), std::string::npos);
}

}  // namespace
}  // namespace deckloc::app
