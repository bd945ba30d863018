#include "firmware_app/output/evaluation_json.hpp"

#include <cmath>

#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::app {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

nlohmann::json value_or_null(bool has_data, double value) {
  return has_data ? nlohmann::json(value) : nlohmann::json(nullptr);
}

// {"count", "rmse<suffix>", "mean<suffix>", "median<suffix>", "max<suffix>"}
nlohmann::json statistics_json(const est::ErrorStatistics& stats, const std::string& suffix) {
  const bool has_data = stats.count > 0;
  return {{"count", stats.count},
          {"rmse" + suffix, value_or_null(has_data, stats.rmse)},
          {"mean" + suffix, value_or_null(has_data, stats.mean)},
          {"median" + suffix, value_or_null(has_data, stats.median)},
          {"max" + suffix, value_or_null(has_data, stats.max)}};
}

nlohmann::json absolute_errors_json(const est::AbsolutePoseErrors& errors) {
  nlohmann::json json = statistics_json(errors.position_m, "_m");
  json["rotation_rmse_deg"] =
      value_or_null(errors.rotation_deg.count > 0, errors.rotation_deg.rmse);
  return json;
}

nlohmann::json alignment_json(const est::AbsoluteTrajectoryError& ate) {
  nlohmann::json json = {{"method", "umeyama_se3"}, {"valid", ate.alignment_valid}};
  if (!ate.alignment_valid) {
    json["translation_m"] = nullptr;
    json["rotation_quaternion_xyzw"] = nullptr;
    json["rotation_rpy_deg"] = nullptr;
    return json;
  }
  const Eigen::Vector3d t = ate.T_gt_est.translation();
  const Eigen::Quaterniond q(ate.T_gt_est.rotation());
  const Eigen::Vector3d rpy_deg =
      est::rpy_from_rotation(ate.T_gt_est.rotation()) * kDegreesPerRadian;
  json["translation_m"] = {t.x(), t.y(), t.z()};
  json["rotation_quaternion_xyzw"] = {q.x(), q.y(), q.z(), q.w()};
  json["rotation_rpy_deg"] = {rpy_deg.x(), rpy_deg.y(), rpy_deg.z()};
  // False on a nearly straight path: the rotation about it is free, and the aligned rotation
  // error (null then) would be that free roll's.
  json["rotation_about_path_determined"] = ate.rotation_about_path_determined;
  return json;
}

nlohmann::json segment_json(const est::SegmentLengthErrors& segment) {
  nlohmann::json translation = statistics_json(segment.translation_percent, "");
  nlohmann::json rotation = statistics_json(segment.rotation_deg_per_m, "");
  translation.erase("count");  // one count for the segment, not one per figure
  rotation.erase("count");
  return {{"length_m", segment.segment_length_m},
          {"count", segment.translation_percent.count},
          {"translation_percent", translation},
          {"rotation_deg_per_m", rotation}};
}

}  // namespace

nlohmann::json to_json(const EvaluationSummary& summary) {
  const est::AssociationCounts& counts = summary.association;
  nlohmann::json json;
  json["poses"] = {{"ground_truth", summary.gt_pose_count}, {"estimate", summary.est_pose_count}};
  json["association"] = {
      {"matched", counts.matched()},
      {"matched_interpolated", counts.matched_interpolated},
      {"matched_nearest", counts.matched_nearest},
      {"unmatched", counts.unmatched()},
      {"unmatched_outside_gt_span", counts.unmatched_outside_gt_span},
      {"unmatched_no_gt_within_tolerance", counts.unmatched_no_gt_within_tolerance},
      {"max_gap_s", summary.options.association.max_gap_s},
      {"max_time_diff_s", summary.options.association.max_time_diff_s}};
  json["ate"] = {{"unaligned", absolute_errors_json(summary.ate.unaligned)},
                 {"aligned", absolute_errors_json(summary.ate.aligned)},
                 {"alignment", alignment_json(summary.ate)}};

  nlohmann::json segments = nlohmann::json::array();
  for (const est::SegmentLengthErrors& segment : summary.rpe.per_length) {
    segments.push_back(segment_json(segment));
  }
  json["rpe"] = {{"start_step", summary.options.relative_pose_error.start_step},
                 {"gt_path_length_m", summary.rpe.gt_path_length_m},
                 {"segments", segments}};
  json["drift_percent_per_10m"] = summary.drift_percent_per_10m.has_value()
                                      ? nlohmann::json(*summary.drift_percent_per_10m)
                                      : nlohmann::json(nullptr);
  if (summary.covariance_consistency) {
    const est::CovarianceConsistency& c = *summary.covariance_consistency;
    const auto figure = [&c](double v) {
      return c.samples > 0 ? nlohmann::json(v) : nlohmann::json(nullptr);
    };
    json["covariance_consistency"] = {
        {"samples", c.samples},
        {"without_uncertainty", c.without_uncertainty},
        {"invalid_uncertainty", c.invalid_uncertainty},
        {"mean_horizontal_nees", figure(c.mean_horizontal_nees)},
        {"honest_mean_horizontal_nees", 2.0},
        {"fraction_within_95_percent_ellipse", figure(c.fraction_within_95)},
        {"mean_yaw_nees", figure(c.mean_yaw_nees)},
        {"honest_mean_yaw_nees", 1.0},
        {"rms_horizontal_error_m", figure(c.rms_horizontal_error_m)},
        {"rms_horizontal_sigma_m", figure(c.rms_horizontal_sigma_m)}};
  }
  return json;
}

}  // namespace deckloc::app
