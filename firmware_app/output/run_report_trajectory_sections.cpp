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
constexpr double kMinHalfSpanM = 0.25;  // the top view never zooms in below 0.5 m
constexpr double kMinHalfErrorM = 0.01;
constexpr double kErrorHeadroom = 1.3;
constexpr int kMetreDecimals = 3;
constexpr int kTopViewSize = 760;       // px, plot width (and largest height)
constexpr int kMinTopViewHeight = 260;  // px: below this a narrow path's y scale is enlarged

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

struct TopViewFrame {
  SvgPlot::Size size;
  AxisRange x, y;
  double y_exaggeration = 1.0;  // y pixels per metre over x pixels per metre
};

// Equal scales on both axes, so turns keep their shape, with the plot's height fitted to the
// path; only a path too narrow for kMinTopViewHeight at equal scale (a straight taxi run) gets its
// own, larger y scale, which the section then states.
TopViewFrame top_view_frame(double x_lo, double x_hi, double y_lo, double y_hi) {
  const double pad = 1.0 + 2.0 * kRangePadding;
  const double hx = std::max(0.5 * (x_hi - x_lo), kMinHalfSpanM) * pad;
  const double hy = std::max(0.5 * (y_hi - y_lo), kMinHalfSpanM) * pad;
  const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
  TopViewFrame f;
  double px_per_m = kTopViewSize / (2.0 * hx);
  double half_x = hx, half_y = hy;
  int height = static_cast<int>(std::lround(2.0 * hy * px_per_m));
  if (height > kTopViewSize) {  // taller than wide: fit the height, widen x to keep the scale
    height = kTopViewSize;
    px_per_m = kTopViewSize / (2.0 * hy);
    half_x = 0.5 * kTopViewSize / px_per_m;
  } else if (height < kMinTopViewHeight) {
    height = kMinTopViewHeight;
    f.y_exaggeration = (kMinTopViewHeight / (2.0 * hy)) / px_per_m;
  } else {
    half_y = 0.5 * height / px_per_m;
  }
  f.size.width = kTopViewSize + f.size.margin_left + f.size.margin_right;
  f.size.height = height + f.size.margin_top + f.size.margin_bottom;
  f.x = {cx - half_x, cx + half_x, "x (deck, toward the bow) [m]"};
  f.y = {cy - half_y, cy + half_y, "y (deck, to port) [m]"};
  return f;
}

// One legend swatch per failure state, in order of first appearance.
void add_band_entry(std::vector<LegendEntry>& legend, const std::string& state) {
  const std::string label = "not ok: " + state;
  if (std::none_of(legend.begin(), legend.end(),
                   [&](const LegendEntry& l) { return l.label == label; })) {
    legend.push_back({label, state_colour(state), false, true});
  }
}

// The intervals where a sensor or estimator was not ok, as translucent bands across a plot over
// time (y spanning `y`), and their legend entries.
std::vector<LegendEntry> shade_failures(SvgPlot& plot, const std::vector<HealthInterval>& intervals,
                                        const AxisRange& y) {
  std::vector<LegendEntry> legend;
  for (const HealthInterval& i : intervals) {
    if (!is_failure_state(i.state)) continue;
    plot.rect(i.t0_s, y.lo, std::max(i.t1_s, i.t0_s), y.hi, state_colour(i.state), kBandOpacity,
              interval_text(i));
    add_band_entry(legend, i.state);
  }
  return legend;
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
    const TopViewFrame frame = top_view_frame(x_lo, x_hi, y_lo, y_hi);
    if (frame.y_exaggeration > 1.0 + 1e-6) {
      body += paragraph("The path is long and narrow, so y is drawn " +
                        format_number(frame.y_exaggeration, 1) +
                        " times the scale of x to show the estimates' lateral errors.");
    }
    SvgPlot plot("top-view", frame.size, frame.x, frame.y);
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
  // Headroom above the largest error keeps the legend off the curves.
  const AxisRange y = {0.0, std::max(max_error * kErrorHeadroom, kMinHalfErrorM),
                       "aligned position error [m]"};
  SvgPlot plot("error", {}, {span.start_s, std::max(span.end_s, span.start_s + 1e-3), "time [s]"},
               y);
  const std::vector<LegendEntry> legend = shade_failures(plot, intervals, y);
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

std::string uncertainty_section(const RunReportInputs& inputs,
                                const std::vector<EstimateEvaluation>& estimates,
                                const std::vector<HealthInterval>& intervals,
                                const TimeSpan& span) {
  const char* const title = "Reported uncertainty versus error";
  std::string body = paragraph(
      "Fusion's horizontal position error against ground truth as the aircraft flies with it "
      "(unaligned: the covariance describes that error), and the radius of the 95 % ellipse "
      "fusion reported with each pose (fused_uncertainty.csv, DL_PoseQuality on CAN). An honest "
      "report has the error inside the radius 95 % of the time and a mean NEES of 2; far inside "
      "it is pessimistic, outside it optimistic.");
  if (!inputs.fused_uncertainty_problem.empty()) {
    body += problem_list({inputs.fused_uncertainty_problem});
  }
  const est::CovarianceConsistency* c = nullptr;
  const ReportTrajectory* fused = nullptr;
  for (const EstimateEvaluation& e : estimates) {
    if (e.summary && e.summary->covariance_consistency &&
        e.summary->covariance_consistency->samples > 0) {
      c = &*e.summary->covariance_consistency;
      fused = e.trajectory;
    }
  }
  if (c == nullptr) {
    body +=
        paragraph(inputs.fused_uncertainty_present
                      ? "No fused pose with a usable uncertainty matched the ground truth."
                      : "No fused_uncertainty.csv in this run (fusion off, or no ground truth to "
                        "judge it against).",
                  "absent");
    return section("uncertainty", title, body);
  }
  body += paragraph(std::to_string(c->samples) + " poses: mean horizontal NEES " +
                    format_number(c->mean_horizontal_nees, 3) + " (2 if honest), " +
                    format_number(100.0 * c->fraction_within_95, 1) +
                    " % inside the 95 % ellipse, heading NEES " +
                    format_number(c->mean_yaw_nees, 3) + " (1 if honest); RMS error " +
                    format_number(c->rms_horizontal_error_m, kMetreDecimals) + " m, RMS 1-sigma " +
                    format_number(c->rms_horizontal_sigma_m, kMetreDecimals) + " m.");
  double top = 0.0;
  Points error, radius;
  for (const est::UncertaintySeriesSample& s : c->series) {
    top = std::max({top, s.horizontal_error_m, s.radius_95_m});
    error.emplace_back(s.t, s.horizontal_error_m);
    radius.emplace_back(s.t, s.radius_95_m);
  }
  const AxisRange y = {0.0, std::max(top * kErrorHeadroom, kMinHalfErrorM), "horizontal [m]"};
  SvgPlot plot("uncertainty", {},
               {span.start_s, std::max(span.end_s, span.start_s + 1e-3), "time [s]"}, y);
  const std::vector<LegendEntry> legend = shade_failures(plot, intervals, y);
  plot.polyline(error, fused->colour, kTrackWidth);
  plot.polyline(radius, fused->colour, kTrackWidth, true);
  std::vector<LegendEntry> lines = {
      {fused->label + " error (unaligned)", fused->colour, false, false},
      {"its reported 95 % radius", fused->colour, true, false}};
  lines.insert(lines.end(), legend.begin(), legend.end());
  plot.legend(lines);
  body += plot.render();
  return section("uncertainty", title, body);
}

}  // namespace deckloc::app::report
