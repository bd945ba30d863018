// report.html: one timeline row per sensor/estimator of health.csv, its states as coloured bands.
#include <algorithm>
#include <map>

#include "firmware_app/output/run_report_sections.hpp"
#include "firmware_app/output/run_report_svg.hpp"

namespace deckloc::app::report {
namespace {

constexpr int kRowHeightPx = 28;
constexpr double kBandHalfHeight = 0.35;  // of a row (rows are 1 apart)
constexpr double kBandOpacity = 0.9;
constexpr int kTimelineMarginLeft = 130;  // room for "lidar_odometry"
// Where a row's band stands when a source's states are instantaneous (t1 == t0): still visible.
constexpr double kMinBandFraction = 0.002;

// Rows in the pipeline's order (sensors, then estimators), then any other source as it appears.
std::vector<std::string> row_order(const std::vector<HealthInterval>& intervals) {
  static const std::vector<std::string> kKnown{"camera", "lidar", "imu", "ground_truth",
                                               "visual_odometry", "lidar_odometry", "fusion",
                                               "calibration"};
  std::vector<std::string> rows;
  for (const std::string& name : kKnown) {
    if (std::any_of(intervals.begin(), intervals.end(),
                    [&](const HealthInterval& i) { return i.source == name; })) {
      rows.push_back(name);
    }
  }
  for (const HealthInterval& i : intervals) {
    if (std::find(rows.begin(), rows.end(), i.source) == rows.end()) rows.push_back(i.source);
  }
  return rows;
}

// metrics.json's count of fusion's verdicts: how often each sensor was in the graph, and why not.
std::string fusion_verdicts(const FusionAccount& fusion) {
  std::string body;
  if (fusion.present) {
    body += paragraph("Fusion's verdicts over the run's " + std::to_string(fusion.nodes) + " nodes (" +
                      std::to_string(fusion.coasted_nodes) +
                      " coasted on the motion model), from metrics.json: at how many nodes each sensor "
                      "was used, or left out and why.");
    body += "<table class=\"data\"><tr><th>sensor</th><th>verdict</th><th>nodes</th></tr>\n";
    for (const FusionVerdictRow& r : fusion.verdicts) {
      body += "<tr><td>" + escape_xml(r.sensor) + "</td><td>" + escape_xml(r.verdict) + "</td><td>" +
              std::to_string(r.nodes) + "</td></tr>\n";
    }
    body += "</table>\n";
  }
  return body + problem_list(fusion.problems);
}

}  // namespace

std::string health_section(const RunReportInputs& inputs,
                           const std::vector<HealthInterval>& intervals, const TimeSpan& span) {
  std::string body = paragraph(
      "Each sensor's and estimator's state from health.csv: a row of health.csv starts a band that "
      "lasts until the next row of the same source (the last until the end of the run). Hover a "
      "band for its reason.");
  if (!inputs.health.present) {
    body += paragraph("health.csv is absent: the run wrote no health record.", "absent");
    return section("health", "Health timeline", body);
  }
  if (intervals.empty()) {
    body += paragraph("health.csv holds no readable state rows.", "absent");
    body += problem_list(inputs.health.problems);
    return section("health", "Health timeline", body);
  }
  const std::vector<std::string> rows = row_order(intervals);
  std::map<std::string, double> row_y;
  std::vector<std::pair<double, std::string>> labels;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    row_y[rows[r]] = static_cast<double>(rows.size() - 1 - r);
    labels.emplace_back(row_y[rows[r]], rows[r]);
  }
  SvgPlot::Size size;
  size.margin_left = kTimelineMarginLeft;
  size.height = size.margin_top + size.margin_bottom + kRowHeightPx * static_cast<int>(rows.size());
  const double t_lo = span.start_s, t_hi = std::max(span.end_s, span.start_s + 1e-3);
  SvgPlot plot("health", size, {t_lo, t_hi, "time [s]"},
               {-0.5, static_cast<double>(rows.size()) - 0.5, ""});
  plot.y_category_labels(labels);
  std::vector<LegendEntry> legend;
  for (const HealthInterval& i : intervals) {
    const double y = row_y[i.source];
    const double t1 = std::max(i.t1_s, i.t0_s + kMinBandFraction * (t_hi - t_lo));
    plot.rect(i.t0_s, y - kBandHalfHeight, t1, y + kBandHalfHeight, state_colour(i.state),
              kBandOpacity,
              i.source + ": " + i.state + " from " + format_number(i.t0_s, 3) + " s to " +
                  format_number(i.t1_s, 3) + " s" + (i.reason.empty() ? "" : " - " + i.reason));
    if (std::none_of(legend.begin(), legend.end(),
                     [&](const LegendEntry& l) { return l.label == i.state; })) {
      legend.push_back({i.state, state_colour(i.state), false, true});
    }
  }
  body += plot.render();
  // The legend as a line of swatches under the plot (inside, it would hide rows).
  body += "<p class=\"legend\">";
  for (const LegendEntry& l : legend) {
    body += "<span class=\"swatch\" style=\"background:" + l.colour + "\"></span>" +
            escape_xml(l.label) + " ";
  }
  body += "</p>\n";
  // The reasons in text as well, for reading without hovering: every not-ok interval.
  std::string table;
  std::size_t listed = 0;
  constexpr std::size_t kMaxRows = 40;
  for (const HealthInterval& i : intervals) {
    if (!is_failure_state(i.state)) continue;
    if (listed++ < kMaxRows) {
      table += "<tr><td>" + escape_xml(i.source) + "</td><td>" + escape_xml(i.state) + "</td><td>" +
               format_number(i.t0_s, 3) + "</td><td>" + format_number(i.t1_s, 3) + "</td><td>" +
               escape_xml(i.reason) + "</td></tr>\n";
    }
  }
  if (listed == 0) {
    body += paragraph("Every sensor and estimator was ok throughout the run.");
  } else {
    body += "<table><tr><th>source</th><th>state</th><th>from [s]</th><th>to [s]</th>"
            "<th>reason</th></tr>\n" + table + "</table>\n";
    if (listed > kMaxRows) {
      body += paragraph(std::to_string(listed - kMaxRows) + " further not-ok intervals are only in "
                        "the timeline and health.csv.");
    }
  }
  body += problem_list(inputs.health.problems);
  body += fusion_verdicts(inputs.fusion);
  return section("health", "Health timeline", body);
}

}  // namespace deckloc::app::report
