#include "firmware_app/output/evaluation_text_report.hpp"

#include <cmath>
#include <iomanip>
#include <locale>
#include <sstream>
#include <string>

#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::app {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;
// Decimals per unit: 0.1 mm, 1 mdeg, 0.001 %, 0.1 mdeg/m -- finer than any figure is meaningful.
constexpr int kMetreDecimals = 4;
constexpr int kDegreeDecimals = 3;
constexpr int kPercentDecimals = 3;
constexpr int kDegreePerMetreDecimals = 4;
constexpr int kSecondDecimals = 3;
constexpr int kSegmentLengthDecimals = 1;
constexpr int kNeesDecimals = 3;
// Column widths, characters: every header and "n/a" fits with at least two spaces to spare.
constexpr int kLabelWidth = 18;
constexpr int kCountWidth = 8;
constexpr int kValueWidth = 10;
constexpr int kWideValueWidth = 16;
constexpr int kIndent = 2;

std::string fixed(double value, int decimals) {
  // Values that round to zero print as 0, not -0.
  if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;
  std::ostringstream text;
  text.imbue(std::locale::classic());
  text << std::fixed << std::setprecision(decimals) << value;
  return text.str();
}

std::string fixed_or_na(bool has_data, double value, int decimals) {
  return has_data ? fixed(value, decimals) : "n/a";
}

std::string vector_text(const Eigen::Vector3d& v, int decimals) {
  return "[" + fixed(v.x(), decimals) + ", " + fixed(v.y(), decimals) + ", " +
         fixed(v.z(), decimals) + "]";
}

void write_association(std::ostream& out, const EvaluationSummary& summary) {
  const est::AssociationCounts& counts = summary.association;
  out << "Poses: ground truth " << summary.gt_pose_count << ", estimate " << summary.est_pose_count
      << "\n"
      << "Association: " << counts.matched() << " matched (" << counts.matched_interpolated
      << " interpolated, " << counts.matched_nearest << " nearest), " << counts.unmatched()
      << " unmatched (" << counts.unmatched_outside_gt_span << " outside gt span, "
      << counts.unmatched_no_gt_within_tolerance << " no gt within "
      << fixed(summary.options.association.max_time_diff_s, kSecondDecimals) << " s)\n";
}

void write_ate_row(std::ostream& out, const char* label, const est::AbsolutePoseErrors& errors) {
  const est::ErrorStatistics& p = errors.position_m;
  const bool has_data = p.count > 0;
  out << std::left << std::setw(kLabelWidth) << label << std::right << std::setw(kCountWidth)
      << p.count << std::setw(kValueWidth) << fixed_or_na(has_data, p.rmse, kMetreDecimals)
      << std::setw(kValueWidth) << fixed_or_na(has_data, p.mean, kMetreDecimals)
      << std::setw(kValueWidth) << fixed_or_na(has_data, p.median, kMetreDecimals)
      << std::setw(kValueWidth) << fixed_or_na(has_data, p.max, kMetreDecimals)
      << std::setw(kWideValueWidth)
      << fixed_or_na(errors.rotation_deg.count > 0, errors.rotation_deg.rmse, kDegreeDecimals) << "\n";
}

void write_ate(std::ostream& out, const est::AbsoluteTrajectoryError& ate) {
  out << std::left << std::setw(kLabelWidth) << "ATE [m]" << std::right << std::setw(kCountWidth)
      << "count" << std::setw(kValueWidth) << "RMSE" << std::setw(kValueWidth) << "mean"
      << std::setw(kValueWidth) << "median" << std::setw(kValueWidth) << "max"
      << std::setw(kWideValueWidth) << "rot RMSE [deg]"
      << "\n";
  write_ate_row(out, "  unaligned", ate.unaligned);
  write_ate_row(out, "  aligned SE(3)", ate.aligned);
  if (ate.alignment_valid) {
    const Eigen::Vector3d rpy_deg =
        est::rpy_from_rotation(ate.T_gt_est.rotation()) * kDegreesPerRadian;
    out << "Alignment T_gt_est: translation "
        << vector_text(ate.T_gt_est.translation(), kMetreDecimals) << " m, roll/pitch/yaw "
        << vector_text(rpy_deg, kDegreeDecimals) << " deg\n";
    if (!ate.rotation_about_path_determined) {
      out << "Aligned rotation error: n/a (the path is too straight to pin the alignment's rotation about it)\n";
    }
  } else {
    out << "Alignment: not computed (fewer than " << est::kMinPosesForAlignment
        << " matched poses)\n";
  }
}

void write_rpe(std::ostream& out, const EvaluationSummary& summary) {
  out << std::left << std::setw(kLabelWidth) << "RPE length [m]" << std::right
      << std::setw(kCountWidth) << "count" << std::setw(kWideValueWidth) << "trans mean [%]"
      << std::setw(kValueWidth) << "RMSE [%]" << std::setw(kValueWidth) << "max [%]"
      << std::setw(kWideValueWidth + kIndent) << "rot mean [deg/m]"
      << "\n";
  for (const est::SegmentLengthErrors& segment : summary.rpe.per_length) {
    const est::ErrorStatistics& trans = segment.translation_percent;
    const bool has_data = trans.count > 0;
    out << std::string(kIndent, ' ') << std::left << std::setw(kLabelWidth - kIndent)
        << fixed(segment.segment_length_m, kSegmentLengthDecimals) << std::right
        << std::setw(kCountWidth) << trans.count << std::setw(kWideValueWidth)
        << fixed_or_na(has_data, trans.mean, kPercentDecimals) << std::setw(kValueWidth)
        << fixed_or_na(has_data, trans.rmse, kPercentDecimals) << std::setw(kValueWidth)
        << fixed_or_na(has_data, trans.max, kPercentDecimals)
        << std::setw(kWideValueWidth + kIndent)
        << fixed_or_na(has_data, segment.rotation_deg_per_m.mean, kDegreePerMetreDecimals) << "\n";
    if (!has_data) {
      out << "    no segment: ground-truth path is only "
          << fixed(summary.rpe.gt_path_length_m, kMetreDecimals) << " m\n";
    }
  }
  out << "Drift per " << fixed(kDriftSegmentLengthM, kSegmentLengthDecimals) << " m: "
      << (summary.drift_percent_per_10m
              ? fixed(*summary.drift_percent_per_10m, kPercentDecimals) + " %"
              : std::string("n/a"))
      << "\n";
}

void write_covariance_consistency(std::ostream& out, const est::CovarianceConsistency& c) {
  out << "Reported uncertainty (unaligned error against it; honest: NEES 2 and 1, 95 % inside):\n";
  if (c.samples == 0) {
    out << "  no pose with a usable reported uncertainty (" << c.without_uncertainty
        << " without one, " << c.invalid_uncertainty << " invalid)\n";
    return;
  }
  out << "  " << c.samples << " poses: horizontal NEES "
      << fixed(c.mean_horizontal_nees, kNeesDecimals) << ", "
      << fixed(100.0 * c.fraction_within_95, kPercentDecimals)
      << " % inside the 95 % ellipse, heading NEES " << fixed(c.mean_yaw_nees, kNeesDecimals)
      << "; RMS error " << fixed(c.rms_horizontal_error_m, kMetreDecimals)
      << " m against RMS sigma " << fixed(c.rms_horizontal_sigma_m, kMetreDecimals) << " m\n";
  if (c.without_uncertainty + c.invalid_uncertainty > 0) {
    out << "  left out: " << c.without_uncertainty << " poses without an uncertainty, "
        << c.invalid_uncertainty << " with an invalid one\n";
  }
}

}  // namespace

void write_evaluation_table(std::ostream& out, const EvaluationSummary& summary) {
  // Built apart and written at once: `out` keeps its own formatting state and locale.
  std::ostringstream table;
  table.imbue(std::locale::classic());
  write_association(table, summary);
  table << "\n";
  write_ate(table, summary.ate);
  table << "\n";
  write_rpe(table, summary);
  if (summary.covariance_consistency) {
    table << "\n";
    write_covariance_consistency(table, *summary.covariance_consistency);
  }
  out << table.str();
}

}  // namespace deckloc::app
