// report.html: the top view of every trajectory and the position error versus time.
#include <algorithm>
#include <cmath>
#include <limits>

#include "firmware_app/output/run_report_sections.hpp"
#include "firmware_app/output/run_report_svg.hpp"

namespace deckloc::app::report {
namespace {

constexpr double kTrackWidth = 2.0;
constexpr double kShadeWidth = 10.0;  // px, the translucent band along a failed stretch
constexpr double kShadeOpacity = 0.35;
constexpr double kBandOpacity = 0.18;  // not-ok bands behind the error curves
constexpr double kRangePadding = 0.05;
constexpr double kMinHalfSpanM = 1.0;  // the top view never zooms in below 2 m
constexpr double kMinHalfErrorM = 0.01;
constexpr int kMetreDecimals = 3;
constexpr int kTopViewSize = 760;

using Points = std::vector<std::pair<double, double>>;

Points xy_of(const est::Trajectory& poses, double t0 = -std::numeric_limits<double>::infinity(),
             double t1 = std::numeric_limits<double>::infinity()) {
  Points points;
  for (const est::TimedPose& p : poses) {
    if (p.t >= t0 && p.t <= t1) points.emplace_back(p.T.translation().x(), p.T.translation().y());
  }
  return points;
}

bool affects(const HealthInterval& interval, const ReportTrajectory& t) {
  return (!t.health_name.empty() && interval.source == t.health_name) ||
         (!t.sensor_name.empty() && interval.source == t.sensor_name);
}

std::string interval_text(const HealthInterval& i) {
  return i.source + " " + i.state + " " + format_number(i.t0_s, 2) + "-" +
         format_number(i.t1_s, 2) + " s" + (i.reason.empty() ? "" : ": " + i.reason);
}

std::string accuracy_table(const std::vector<EstimateEvaluation>& estimates) {
  std::string html =
      "<table><tr><th>estimate</th><th>file</th><th>poses matched</th><th>ATE RMSE [m]</th>"
      "<th>max error [m]</th><th>drawn</th></tr>\n";
  for (const EstimateEvaluation& e : estimates) {
    const ReportTrajectory& t = *e.trajectory;
    html += "<tr><td>" + escape_xml(t.label) + "</td><td>" + escape_xml(t.file) + "</td>";
    if (!t.present) {
      html += "<td colspan=\"4\">not written by this run</td></tr>\n";
      continue;
    }
    if (e.summary && e.summary->ate.alignment_valid) {
      const auto& a = e.summary->ate.aligned.position_m;
      html += "<td>" + std::to_string(e.summary->association.matched()) + "</td><td>" +
              format_number(a.rmse, kMetreDecimals) + "</td><td>" +
              format_number(a.max, kMetreDecimals) + "</td><td>SE(3)-aligned</td></tr>\n";
    } else {
      html += "<td colspan=\"3\">" +
              escape_xml(e.problem.empty() ? "no ground truth to align to" : e.problem) +
              "</td><td>as written</td></tr>\n";
    }
  }
  return html + "</table>\n";
}

// One legend swatch per failure state, in order of first appearance.
void add_band_entry(std::vector<LegendEntry>& legend, const std::string& state) {
  const std::string label = "not ok: " + state;
  if (std::none_of(legend.begin(), legend.end(),
                   [&](const LegendEntry& l) { return l.label == label; })) {
    legend.push_back({label, state_colour(state), false, true});
  }
}

}  // namespace

std::string top_view_section(const RunReportInputs& inputs,
                             const std::vector<EstimateEvaluation>& estimates,
                             const std::vector<HealthInterval>& intervals) {
  std::string body = paragraph(
      "Top view of the deck frame (x toward the bow, y to port). Each estimate is mapped onto the "
      "ground truth by the rigid SE(3) transform (Umeyama least squares, no scale) that the run's "
      "accuracy summary and metrics.json use, so the drawn offset is the shape error the ATE "
      "figures measure. Shaded stretches: where the estimate's sensor or estimator was not ok "
      "(health.csv; hover for the reason).");
  body += accuracy_table(estimates);
  // Equal scales on both axes, so turns keep their shape.
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  const auto extend = [&](const est::Trajectory& poses) {
    for (const est::TimedPose& p : poses) {
      x_lo = std::min(x_lo, p.T.translation().x());
      x_hi = std::max(x_hi, p.T.translation().x());
      y_lo = std::min(y_lo, p.T.translation().y());
      y_hi = std::max(y_hi, p.T.translation().y());
    }
  };
  extend(inputs.ground_truth.poses);
  bool any = !inputs.ground_truth.poses.empty();
  for (const EstimateEvaluation& e : estimates) {
    extend(e.poses);
    any = any || !e.poses.empty();
  }
  if (!any) {
    body += paragraph("No trajectory to draw: the run wrote no readable groundtruth.tum, fused.tum, "
                      "vo.tum or lo.tum.", "absent");
  } else {
    const double half = std::max({0.5 * (x_hi - x_lo), 0.5 * (y_hi - y_lo), kMinHalfSpanM}) *
                        (1.0 + 2.0 * kRangePadding);
    const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
    SvgPlot::Size size;
    size.width = kTopViewSize + size.margin_left + size.margin_right;
    size.height = kTopViewSize + size.margin_top + size.margin_bottom;
    SvgPlot plot("top-view", size, {cx - half, cx + half, "x (deck, toward the bow) [m]"},
                 {cy - half, cy + half, "y (deck, to port) [m]"});
    std::vector<LegendEntry> bands;
    for (const EstimateEvaluation& e : estimates) {
      for (const HealthInterval& i : intervals) {
        if (!is_failure_state(i.state) || !affects(i, *e.trajectory)) continue;
        const Points stretch = xy_of(e.poses.empty() ? inputs.ground_truth.poses : e.poses,
                                     i.t0_s, i.t1_s);
        if (stretch.empty()) continue;
        plot.polyline(stretch, state_colour(i.state), kShadeWidth, false, kShadeOpacity);
        add_band_entry(bands, i.state);
      }
    }
    std::vector<LegendEntry> legend;
    if (!inputs.ground_truth.poses.empty()) {
      plot.polyline(xy_of(inputs.ground_truth.poses), inputs.ground_truth.colour, kTrackWidth, true);
      legend.push_back({"ground truth", inputs.ground_truth.colour, true, false});
    }
    for (const EstimateEvaluation& e : estimates) {
      if (e.poses.empty()) continue;
      plot.polyline(xy_of(e.poses), e.trajectory->colour, kTrackWidth);
      legend.push_back({e.trajectory->label + (e.aligned ? " (aligned)" : " (as written)"),
                        e.trajectory->colour, false, false});
    }
    legend.insert(legend.end(), bands.begin(), bands.end());
    // Start marker on the ground truth (or the first estimate).
    const est::Trajectory& first =
        !inputs.ground_truth.poses.empty() ? inputs.ground_truth.poses : estimates.front().poses;
    if (!first.empty()) {
      plot.text(first.front().T.translation().x(), first.front().T.translation().y(), "start");
    }
    plot.legend(legend);
    body += plot.render();
  }
  if (!inputs.ground_truth.problem.empty()) body += problem_list({inputs.ground_truth.problem});
  std::vector<std::string> problems;
  for (const EstimateEvaluation& e : estimates) {
    if (!e.problem.empty()) problems.push_back(e.problem);
  }
  body += problem_list(problems);
  return section("top-view", "Top view: trajectories on the deck", body);
}

std::string error_section(const std::vector<EstimateEvaluation>& estimates,
                          const std::vector<HealthInterval>& intervals, const TimeSpan& span) {
  std::string body = paragraph(
      "Position error of each estimate against ground truth at the estimate's own stamps (ground "
      "truth interpolated to them), after the same SE(3) alignment as the top view. Bands behind "
      "the curves: intervals where a sensor or estimator was not ok, coloured by state.");
  double max_error = 0.0;
  bool any = false;
  for (const EstimateEvaluation& e : estimates) {
    if (!e.summary || !e.summary->ate.alignment_valid) continue;
    for (const auto& s : e.summary->ate.aligned.position_series_m) {
      max_error = std::max(max_error, s.error);
      any = true;
    }
  }
  if (!any) {
    body += paragraph("No error to plot: the run has no ground truth, or no estimate with at least "
                      "three poses matched to it.", "absent");
    return section("error", "Position error versus time", body);
  }
  SvgPlot plot("error", {}, {span.start_s, span.end_s, "time [s]"},
               padded_range(0.0, max_error, kRangePadding, kMinHalfErrorM,
                            "aligned position error [m]"));
  const AxisRange y = padded_range(0.0, max_error, kRangePadding, kMinHalfErrorM, "");
  std::vector<LegendEntry> legend;
  for (const HealthInterval& i : intervals) {
    if (!is_failure_state(i.state)) continue;
    plot.rect(i.t0_s, y.lo, std::max(i.t1_s, i.t0_s), y.hi, state_colour(i.state), kBandOpacity,
              interval_text(i));
    add_band_entry(legend, i.state);
  }
  std::vector<LegendEntry> lines;
  for (const EstimateEvaluation& e : estimates) {
    if (!e.summary || !e.summary->ate.alignment_valid) continue;
    Points points;
    for (const auto& s : e.summary->ate.aligned.position_series_m) points.emplace_back(s.t, s.error);
    plot.polyline(points, e.trajectory->colour, kTrackWidth);
    lines.push_back({e.trajectory->label + " (RMSE " +
                         format_number(e.summary->ate.aligned.position_m.rmse, kMetreDecimals) +
                         " m)",
                     e.trajectory->colour, false, false});
  }
  lines.insert(lines.end(), legend.begin(), legend.end());
  plot.legend(lines);
  body += plot.render();
  return section("error", "Position error versus time", body);
}

}  // namespace deckloc::app::report
