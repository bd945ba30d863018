// The pieces every section of report.html shares (run_report_sections.hpp).
#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>

#include "firmware_app/output/run_report_sections.hpp"
#include "firmware_app/output/run_report_svg.hpp"

namespace deckloc::app::report {

std::vector<HealthInterval> health_intervals(const std::vector<HealthRow>& rows, double run_end_s) {
  std::vector<HealthInterval> intervals;
  std::map<std::string, std::size_t> open;  // source -> index of its current interval
  for (const HealthRow& row : rows) {
    if (const auto it = open.find(row.source); it != open.end()) {
      intervals[it->second].t1_s = std::max(row.stamp_s, intervals[it->second].t0_s);
    }
    open[row.source] = intervals.size();
    intervals.push_back({row.source, row.state, row.reason, row.stamp_s, row.stamp_s});
  }
  for (const auto& [source, index] : open) {
    intervals[index].t1_s = std::max(run_end_s, intervals[index].t0_s);
  }
  return intervals;
}

std::string state_colour(const std::string& state) {
  // Green to red by severity; ended and paused are neutral (the input finished or the mode paused
  // the part, nothing failed).
  static const std::map<std::string, std::string> colours{
      {"ok", "#2ca02c"},   {"weak", "#e6b800"},  {"degenerate", "#ff7f0e"},
      {"lost", "#d62728"}, {"error", "#9467bd"}, {"ended", "#8c8c8c"}, {"paused", "#bdbdbd"}};
  const auto it = colours.find(state);
  return it == colours.end() ? "#17becf" : it->second;
}

// A pause is the mode asked for (DL_ModeRequest), not a failure.
bool is_failure_state(const std::string& state) { return state != "ok" && state != "ended" && state != "paused"; }

std::vector<EstimateEvaluation> evaluate_for_report(const RunReportInputs& inputs) {
  std::vector<EstimateEvaluation> result;
  const bool have_gt = inputs.ground_truth.present && inputs.ground_truth.problem.empty() &&
                       !inputs.ground_truth.poses.empty();
  for (const ReportTrajectory& t : inputs.estimates) {
    EstimateEvaluation e;
    e.trajectory = &t;
    if (!t.present || !t.problem.empty()) {
      e.problem = t.problem;
      result.push_back(std::move(e));
      continue;
    }
    e.poses = t.poses;
    if (have_gt && !t.poses.empty()) {
      try {
        // Fusion's reported uncertainty is judged with its poses (the uncertainty section).
        const bool judged = t.file == "fused.tum" && inputs.fused_uncertainty_present &&
                            inputs.fused_uncertainty_problem.empty();
        e.summary = evaluate_trajectories(inputs.ground_truth.poses, t.poses, {},
                                          judged ? &inputs.fused_uncertainty : nullptr);
        if (e.summary->ate.alignment_valid) {
          for (est::TimedPose& p : e.poses) p.T = e.summary->ate.T_gt_est * p.T;
          e.aligned = true;
        }
      } catch (const std::exception& error) {
        e.problem = t.file + ": cannot be evaluated against groundtruth.tum: " + error.what();
      }
    }
    result.push_back(std::move(e));
  }
  return result;
}

TimeSpan run_time_span(const RunReportInputs& inputs) {
  TimeSpan span{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                false};
  const auto add = [&span](double t) {
    span.start_s = std::min(span.start_s, t);
    span.end_s = std::max(span.end_s, t);
    span.known = true;
  };
  for (const est::TimedPose& p : inputs.ground_truth.poses) add(p.t);
  for (const ReportTrajectory& t : inputs.estimates) {
    for (const est::TimedPose& p : t.poses) add(p.t);
  }
  for (const HealthRow& r : inputs.health.rows) add(r.stamp_s);
  for (const TimingRow& r : inputs.timing.rows) add(r.data_stamp_s);
  for (const ExtrinsicRow& r : inputs.extrinsic.rows) add(r.stamp_s);
  if (!span.known) span.start_s = span.end_s = 0.0;
  return span;
}

std::string section(const std::string& id, const std::string& title, const std::string& body) {
  return "<section id=\"" + escape_xml(id) + "\">\n<h2>" + escape_xml(title) + "</h2>\n" + body +
         "</section>\n";
}

std::string paragraph(const std::string& text, const std::string& css_class) {
  return "<p class=\"" + escape_xml(css_class) + "\">" + escape_xml(text) + "</p>\n";
}

std::string problem_list(const std::vector<std::string>& problems) {
  if (problems.empty()) return {};
  // Thousands of bad lines would drown the page; the count says how many were left out.
  constexpr std::size_t kMaxListed = 20;
  std::string html = "<ul class=\"problem\">\n";
  for (std::size_t i = 0; i < problems.size() && i < kMaxListed; ++i) {
    html += "<li>" + escape_xml(problems[i]) + "</li>\n";
  }
  if (problems.size() > kMaxListed) {
    html += "<li>... and " + std::to_string(problems.size() - kMaxListed) + " more</li>\n";
  }
  return html + "</ul>\n";
}

std::string base64_encode(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  if (const std::size_t rest = bytes.size() - i; rest > 0) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (rest == 2) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += rest == 2 ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace deckloc::app::report
