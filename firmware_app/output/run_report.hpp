#pragma once
// report.html: one self-contained page (inline SVG, an embedded PNG, no script, nothing fetched)
// that shows what a run did, read back from the files the run wrote into its output directory:
//   #top-view     x-y of ground truth and every estimate (SE(3)-aligned as the accuracy summary
//                 aligns them), intervals where a sensor/estimator was not ok shaded on the track
//   #error        aligned position error versus time, not-ok intervals as bands
//   #health       one timeline row per sensor/estimator, state as coloured bands, reasons as
//                 tooltips
//   #calibration  the extrinsic estimate (extrinsic.csv) versus truth over time
//   #overlay      lidar points drawn on a camera frame (overlay.png, see run_report_overlay.hpp)
//   #timing       per-task histograms of wall and CPU ms (timing.csv) with p50/p99
// A missing or broken input never aborts: its section says what was missing or which FILE:LINE
// was wrong, and the rest of the report is drawn.
#include <optional>
#include <string>
#include <vector>

#include "estimation/evaluation/covariance_consistency.hpp"
#include "estimation/evaluation/trajectory.hpp"
#include "firmware_app/output/run_report_inputs.hpp"

namespace deckloc::app {

inline constexpr const char* kRunReportFile = "report.html";
inline constexpr const char* kOverlayPngFile = "overlay.png";

// One trajectory file of the run (absent, unreadable or read).
struct ReportTrajectory {
  std::string file;         // e.g. "fused.tum"
  std::string label;        // e.g. "fused"
  std::string colour;       // SVG colour of its line
  std::string health_name;  // estimator name in health.csv whose state shades it ("" for gt)
  std::string sensor_name;  // sensor it depends on in health.csv ("" when none or several)
  bool present = false;
  std::string problem;  // why it could not be read (FILE:LINE: what), empty when fine
  est::Trajectory poses;
};

struct RunReportInputs {
  std::string run_dir;  // as given, shown in the title
  ReportTrajectory ground_truth;
  std::vector<ReportTrajectory> estimates;  // fused, visual, lidar: in that order
  report::LoadedRows<report::HealthRow> health;
  report::LoadedRows<report::TimingRow> timing;
  report::LoadedRows<report::ExtrinsicRow> extrinsic;
  report::FusionAccount fusion;  // from metrics.json
  // fused_uncertainty.csv: fusion's uncertainty with each fused pose (pose_uncertainty_csv.hpp).
  bool fused_uncertainty_present = false;
  std::vector<est::ReportedPoseUncertainty> fused_uncertainty;
  std::string fused_uncertainty_problem;  // why it could not be read, empty when fine
  bool overlay_present = false;
  std::string overlay_png;      // the file's bytes when it is a PNG
  std::string overlay_problem;  // why it is not shown, when present but unusable
};

// Reads every input the report uses from `run_dir`; never throws for a missing or bad file.
RunReportInputs load_run_report_inputs(const std::string& run_dir);

// The whole HTML page. Pure: the same inputs give the same bytes.
std::string build_run_report_html(const RunReportInputs& inputs);

struct RunReportResult {
  std::string path;                   // the report written, empty when writing failed
  std::vector<std::string> problems;  // input problems shown in the report, and write errors
};

// Loads, builds and writes run_dir/report.html atomically (a temporary file renamed over it), so
// a reader never sees half a report. Never throws: a write failure is returned as a problem.
RunReportResult write_run_report(const std::string& run_dir);

}  // namespace deckloc::app
