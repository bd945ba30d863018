#pragma once
// The sections of report.html (see run_report.hpp), each a function of the loaded inputs that
// returns one <section id=...> element. Shared here: the health intervals, the trajectory
// evaluation (the accuracy summary's, reused) and the run's time span.
#include <optional>
#include <string>
#include <vector>

#include "firmware_app/output/run_report.hpp"
#include "firmware_app/output/trajectory_evaluation.hpp"

namespace deckloc::app::report {

// One stretch of constant state of one source in health.csv.
struct HealthInterval {
  std::string source;
  std::string state;
  std::string reason;
  double t0_s = 0.0;
  double t1_s = 0.0;
};

// Each row starts an interval of its source that lasts until that source's next row; a source's
// last interval lasts until `run_end_s` (or its own stamp, if later). Rows must be in file order.
std::vector<HealthInterval> health_intervals(const std::vector<HealthRow>& rows, double run_end_s);

// The colour of a health state in every section; unknown states get a colour of their own.
std::string state_colour(const std::string& state);
// True for the states that mean "not ok" (everything except ok and ended).
bool is_failure_state(const std::string& state);

// An estimate as the report draws it: evaluated against ground truth exactly as `deckloc run`'s
// accuracy summary does (evaluate_trajectories, Umeyama SE(3) alignment), and its poses mapped
// through that alignment into the ground truth's deck frame.
struct EstimateEvaluation {
  const ReportTrajectory* trajectory = nullptr;
  std::optional<EvaluationSummary> summary;  // empty without ground truth or on an error
  bool aligned = false;                      // poses below are aligned (else as written)
  est::Trajectory poses;
  std::string problem;
};

std::vector<EstimateEvaluation> evaluate_for_report(const RunReportInputs& inputs);

// Earliest and latest stamp of any input (trajectories, health, timing, extrinsic), seconds.
struct TimeSpan {
  double start_s = 0.0;
  double end_s = 0.0;
  bool known = false;
};
TimeSpan run_time_span(const RunReportInputs& inputs);

// <section id="ID"><h2>TITLE</h2>BODY</section>
std::string section(const std::string& id, const std::string& title, const std::string& body);
// A paragraph of escaped text with a CSS class ("note", "absent", "problem").
std::string paragraph(const std::string& text, const std::string& css_class = "note");
// A list of input problems (escaped), empty string when there are none.
std::string problem_list(const std::vector<std::string>& problems);

std::string top_view_section(const RunReportInputs& inputs,
                             const std::vector<EstimateEvaluation>& estimates,
                             const std::vector<HealthInterval>& intervals);
std::string error_section(const std::vector<EstimateEvaluation>& estimates,
                          const std::vector<HealthInterval>& intervals, const TimeSpan& span);
// Fusion's reported uncertainty against its error: the unaligned horizontal error of each fused
// pose and the radius of its reported 95 % ellipse, with the NEES figures.
std::string uncertainty_section(const RunReportInputs& inputs,
                                const std::vector<EstimateEvaluation>& estimates,
                                const std::vector<HealthInterval>& intervals, const TimeSpan& span);
std::string health_section(const RunReportInputs& inputs,
                           const std::vector<HealthInterval>& intervals, const TimeSpan& span);
std::string calibration_section(const RunReportInputs& inputs, const TimeSpan& span);
std::string overlay_section(const RunReportInputs& inputs);
std::string timing_section(const RunReportInputs& inputs);

// RFC 4648 base64 (with padding), for embedding the overlay PNG as a data: URI.
std::string base64_encode(const std::string& bytes);

}  // namespace deckloc::app::report
