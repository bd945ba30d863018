// report.html: the camera-lidar extrinsic estimate (extrinsic.csv) versus truth over time.
#include <algorithm>
#include <array>
#include <cmath>

#include "estimation/geometry/rigid_transform.hpp"
#include "firmware_app/output/run_report_sections.hpp"
#include "firmware_app/output/run_report_svg.hpp"

namespace deckloc::app::report {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;
constexpr double kCentimetresPerMetre = 100.0;
constexpr double kLineWidth = 2.0;
constexpr double kRangePadding = 0.1;
constexpr double kMinHalfSpanCm = 1.0;
constexpr double kMinHalfSpanDeg = 0.5;
constexpr int kPlotHeight = 260;
const std::array<const char*, 3> kAxisColours{"#d62728", "#2ca02c", "#1f77b4"};

using Points = std::vector<std::pair<double, double>>;

// A plot of three components over time: estimate solid, truth dashed (when known).
std::string component_plot(const std::string& id, const std::vector<ExtrinsicRow>& rows,
                           const TimeSpan& span, const std::array<const char*, 3>& names,
                           const std::string& unit_label, double min_half,
                           Eigen::Vector3d (*component)(const Eigen::Isometry3d&)) {
  std::array<Points, 3> est, truth;
  double lo = 1e300, hi = -1e300;
  for (const ExtrinsicRow& r : rows) {
    const Eigen::Vector3d e = component(r.estimate);
    for (int k = 0; k < 3; ++k) {
      est[k].emplace_back(r.stamp_s, e[k]);
      lo = std::min(lo, e[k]);
      hi = std::max(hi, e[k]);
    }
    if (r.truth) {
      const Eigen::Vector3d t = component(*r.truth);
      for (int k = 0; k < 3; ++k) {
        truth[k].emplace_back(r.stamp_s, t[k]);
        lo = std::min(lo, t[k]);
        hi = std::max(hi, t[k]);
      }
    }
  }
  SvgPlot::Size size;
  size.height = kPlotHeight;
  size.legend_outside = true;
  size.margin_right = SvgPlot::kOutsideLegendWidth;
  SvgPlot plot(id, size, {span.start_s, std::max(span.end_s, span.start_s + 1e-3), "time [s]"},
               padded_range(lo, hi, kRangePadding, min_half, unit_label));
  std::vector<LegendEntry> legend;
  for (int k = 0; k < 3; ++k) {
    plot.polyline(est[k], kAxisColours[k], kLineWidth);
    legend.push_back({std::string(names[k]) + " estimate", kAxisColours[k], false, false});
    if (!truth[k].empty()) {
      plot.polyline(truth[k], kAxisColours[k], kLineWidth, true);
      legend.push_back({std::string(names[k]) + " truth", kAxisColours[k], true, false});
    }
  }
  plot.legend(legend);
  return plot.render();
}

Eigen::Vector3d translation_cm(const Eigen::Isometry3d& T) {
  return T.translation() * kCentimetresPerMetre;
}

Eigen::Vector3d rpy_deg(const Eigen::Isometry3d& T) {
  return est::rpy_from_rotation(T.rotation()) * kDegreesPerRadian;
}

}  // namespace

std::string calibration_section(const RunReportInputs& inputs, const TimeSpan& span) {
  const std::string title = "Calibration: extrinsic estimate versus truth";
  std::string body;
  const auto& loaded = inputs.extrinsic;
  if (!loaded.present) {
    body += paragraph("This run produced no calibration estimate: extrinsic.csv is absent, so "
                      "there is nothing to plot.", "absent");
    return section("calibration", title, body);
  }
  if (loaded.rows.empty()) {
    body += paragraph("extrinsic.csv holds no readable estimate, so there is nothing to plot.",
                      "absent");
    body += problem_list(loaded.problems);
    return section("calibration", title, body);
  }
  const bool has_truth = std::any_of(loaded.rows.begin(), loaded.rows.end(),
                                     [](const ExtrinsicRow& r) { return r.truth.has_value(); });
  body += paragraph(
      "T_camera_lidar from extrinsic.csv (" + std::to_string(loaded.rows.size()) +
      " estimates): translation in centimetres and roll/pitch/yaw (ZYX) in degrees; solid the "
      "estimate, dashed the truth" + (has_truth ? "." : " (extrinsic.csv carries no truth columns, "
                                                        "so only the estimate is drawn)."));
  body += component_plot("calibration-translation", loaded.rows, span, {"x", "y", "z"},
                         "translation [cm]", kMinHalfSpanCm, &translation_cm);
  body += component_plot("calibration-rotation", loaded.rows, span, {"roll", "pitch", "yaw"},
                         "rotation [deg]", kMinHalfSpanDeg, &rpy_deg);
  const ExtrinsicRow& last = loaded.rows.back();
  if (last.truth) {
    const Eigen::Isometry3d delta = last.truth->inverse() * last.estimate;
    body += paragraph("Last estimate at " + format_number(last.stamp_s, 2) + " s: translation error " +
                      format_number(delta.translation().norm() * kCentimetresPerMetre, 2) +
                      " cm, rotation error " +
                      format_number(Eigen::AngleAxisd(delta.rotation()).angle() * kDegreesPerRadian, 3) +
                      " deg.");
  }
  body += problem_list(loaded.problems);
  return section("calibration", title, body);
}

}  // namespace deckloc::app::report
