#include "firmware_app/output/run_report.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "firmware_app/output/pose_uncertainty_csv.hpp"
#include "firmware_app/output/run_report_sections.hpp"
#include "firmware_app/output/run_report_svg.hpp"
#include "firmware_app/output/tum_trajectory_io.hpp"

namespace deckloc::app {
namespace {

constexpr char kPngSignature[] = "\x89PNG\r\n\x1a\n";
constexpr std::size_t kPngSignatureLength = 8;

// Page style: readable without any external font or script.
constexpr const char* kStyle = R"(<style>
body { font-family: sans-serif; margin: 1.5em; color: #222; max-width: 1200px; }
section { margin: 1.5em 0 2.5em; border-top: 1px solid #ccc; }
h2 { font-size: 1.25em; }
table { border-collapse: collapse; margin: 0.5em 0; }
td, th { border: 1px solid #ccc; padding: 2px 8px; text-align: left; font-size: 0.9em; }
p.absent { color: #8a4b00; font-weight: bold; }
p.problem, ul.problem { color: #b00020; }
.grid { display: flex; flex-wrap: wrap; gap: 12px; }
figure.task { margin: 0 0 1em; }
div.panel { font-size: 0.85em; color: #555; }
figcaption { font-size: 0.9em; }
span.swatch { display: inline-block; width: 14px; height: 10px; margin: 0 4px 0 10px; }
img { max-width: 100%; }
</style>
)";

ReportTrajectory read_trajectory(const std::filesystem::path& dir, const char* file,
                                 const char* label, const char* colour, const char* health_name,
                                 const char* sensor_name) {
  ReportTrajectory t{file, label, colour, health_name, sensor_name, false, {}, {}};
  const std::filesystem::path path = dir / file;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return t;
  t.present = true;
  try {
    t.poses = read_tum_trajectory(path.string());
  } catch (const std::exception& e) {
    t.problem = e.what();  // "FILE:LINE: what: 'text'" from the reader
  }
  return t;
}

void read_overlay(const std::filesystem::path& path, RunReportInputs& inputs) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return;
  inputs.overlay_present = true;
  std::ifstream file(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  if (!file) {
    inputs.overlay_problem = path.string() + ": cannot be read";
    return;
  }
  std::string data = bytes.str();
  if (data.size() < kPngSignatureLength || data.compare(0, kPngSignatureLength, kPngSignature) != 0) {
    inputs.overlay_problem = path.string() + ": not a PNG file (bad signature), not embedded";
    return;
  }
  inputs.overlay_png = std::move(data);
}

}  // namespace

RunReportInputs load_run_report_inputs(const std::string& run_dir) {
  const std::filesystem::path dir(run_dir);
  RunReportInputs in;
  in.run_dir = run_dir;
  in.ground_truth = read_trajectory(dir, "groundtruth.tum", "ground truth", "#000000", "", "");
  in.estimates.push_back(read_trajectory(dir, "fused.tum", "fused", "#d62728", "fusion", ""));
  in.estimates.push_back(
      read_trajectory(dir, "vo.tum", "visual", "#1f77b4", "visual_odometry", "camera"));
  in.estimates.push_back(
      read_trajectory(dir, "lo.tum", "lidar", "#2ca02c", "lidar_odometry", "lidar"));
  in.health = report::read_health_csv((dir / "health.csv").string());
  in.timing = report::read_timing_csv((dir / "timing.csv").string());
  in.extrinsic = report::read_extrinsic_csv((dir / "extrinsic.csv").string());
  in.fusion = report::read_fusion_account((dir / "metrics.json").string());
  const std::filesystem::path uncertainty = dir / uncertainty_file_for("fused.tum");
  if (std::filesystem::exists(uncertainty)) {
    in.fused_uncertainty_present = true;
    try {
      in.fused_uncertainty = read_pose_uncertainty_csv(uncertainty.string());
    } catch (const std::exception& e) {
      in.fused_uncertainty_problem = e.what();
    }
  }
  read_overlay(dir / kOverlayPngFile, in);
  return in;
}

std::string build_run_report_html(const RunReportInputs& inputs) {
  using namespace report;
  const TimeSpan span = run_time_span(inputs);
  const std::vector<HealthInterval> intervals = health_intervals(inputs.health.rows, span.end_s);
  const std::vector<EstimateEvaluation> estimates = evaluate_for_report(inputs);
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                     "<title>deckloc run report: " + escape_xml(inputs.run_dir) + "</title>\n";
  html += kStyle;
  html += "</head>\n<body>\n<h1>deckloc run report</h1>\n";
  html += paragraph("Run directory " + inputs.run_dir + "; data from " +
                    format_number(span.start_s, 3) + " s to " + format_number(span.end_s, 3) +
                    " s. Written by deckloc " DECKLOC_VERSION " at the end of the run from the "
                    "files beside it.");
  html += top_view_section(inputs, estimates, intervals);
  html += error_section(estimates, intervals, span);
  html += uncertainty_section(inputs, estimates, intervals, span);
  html += health_section(inputs, intervals, span);
  html += calibration_section(inputs, span);
  html += overlay_section(inputs);
  html += timing_section(inputs);
  html += "</body>\n</html>\n";
  return html;
}

RunReportResult write_run_report(const std::string& run_dir) {
  RunReportResult result;
  std::string html;
  try {
    const RunReportInputs inputs = load_run_report_inputs(run_dir);
    for (const auto* problems :
         {&inputs.health.problems, &inputs.timing.problems, &inputs.extrinsic.problems, &inputs.fusion.problems}) {
      result.problems.insert(result.problems.end(), problems->begin(), problems->end());
    }
    if (!inputs.ground_truth.problem.empty()) result.problems.push_back(inputs.ground_truth.problem);
    for (const ReportTrajectory& t : inputs.estimates) {
      if (!t.problem.empty()) result.problems.push_back(t.problem);
    }
    if (!inputs.overlay_problem.empty()) result.problems.push_back(inputs.overlay_problem);
    if (!inputs.fused_uncertainty_problem.empty()) {
      result.problems.push_back(inputs.fused_uncertainty_problem);
    }
    html = build_run_report_html(inputs);
  } catch (const std::exception& e) {
    result.problems.push_back(std::string("report.html not written: ") + e.what());
    return result;
  }
  const std::filesystem::path final_path = std::filesystem::path(run_dir) / kRunReportFile;
  const std::filesystem::path temp_path =
      std::filesystem::path(run_dir) / (std::string(kRunReportFile) + ".tmp");
  {
    std::ofstream file(temp_path, std::ios::binary | std::ios::trunc);
    file << html;
    file.close();
    if (!file) {
      result.problems.push_back(temp_path.string() + ": cannot write the report");
      std::error_code ignored;
      std::filesystem::remove(temp_path, ignored);
      return result;
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp_path, final_path, ec);
  if (ec) {
    result.problems.push_back(final_path.string() + ": cannot rename the report into place: " +
                              ec.message());
    std::filesystem::remove(temp_path, ec);
    return result;
  }
  result.path = final_path.string();
  return result;
}

}  // namespace deckloc::app
