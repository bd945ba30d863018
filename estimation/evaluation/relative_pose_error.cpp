#include "estimation/evaluation/relative_pose_error.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::est {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;
constexpr double kPercent = 100.0;

// Ground-truth path length from the first pair to each pair.
std::vector<double> cumulative_gt_path_length(const std::vector<AssociatedPose>& pairs) {
  std::vector<double> length(pairs.size(), 0.0);
  for (std::size_t i = 1; i < pairs.size(); ++i) {
    length[i] = length[i - 1] +
                (pairs[i].gt_pose.translation() - pairs[i - 1].gt_pose.translation()).norm();
  }
  return length;
}

SegmentLengthErrors errors_over_length(const std::vector<AssociatedPose>& pairs,
                                       const std::vector<double>& path_length,
                                       double segment_length_m, std::size_t start_step) {
  std::vector<double> translation_percent;
  std::vector<double> rotation_deg_per_m;
  // Path length never decreases, so the end of the segment from a later start is never earlier:
  // one forward-moving end index makes the whole search linear.
  std::size_t end = 0;
  for (std::size_t start = 0; start < pairs.size(); start += start_step) {
    end = std::max(end, start + 1);
    while (end < pairs.size() && path_length[end] - path_length[start] < segment_length_m) ++end;
    if (end >= pairs.size()) break;  // no later start can complete a segment either

    const double travelled_m = path_length[end] - path_length[start];
    const Eigen::Isometry3d gt_motion = pairs[start].gt_pose.inverse() * pairs[end].gt_pose;
    const Eigen::Isometry3d est_motion = pairs[start].est_pose.inverse() * pairs[end].est_pose;
    const Eigen::Isometry3d error = gt_motion.inverse() * est_motion;
    translation_percent.push_back(kPercent * error.translation().norm() / travelled_m);
    rotation_deg_per_m.push_back(kDegreesPerRadian * rotation_angle(error) / travelled_m);
  }
  SegmentLengthErrors errors;
  errors.segment_length_m = segment_length_m;
  errors.translation_percent = summarize_errors(std::move(translation_percent));
  errors.rotation_deg_per_m = summarize_errors(std::move(rotation_deg_per_m));
  return errors;
}

}  // namespace

RelativePoseError compute_relative_pose_error(const std::vector<AssociatedPose>& pairs,
                                              const RelativePoseErrorConfig& config) {
  if (config.start_step == 0) throw std::invalid_argument("RPE start_step must be >= 1");
  for (const double length : config.segment_lengths_m) {
    if (!(length > 0.0) || !std::isfinite(length)) {
      throw std::invalid_argument("RPE segment lengths must be positive and finite");
    }
  }
  const std::vector<double> path_length = cumulative_gt_path_length(pairs);

  RelativePoseError rpe;
  rpe.gt_path_length_m = path_length.empty() ? 0.0 : path_length.back();
  for (const double length : config.segment_lengths_m) {
    rpe.per_length.push_back(errors_over_length(pairs, path_length, length, config.start_step));
  }
  return rpe;
}

std::optional<double> mean_translation_percent(const RelativePoseError& rpe,
                                               double segment_length_m) {
  for (const SegmentLengthErrors& errors : rpe.per_length) {
    if (errors.segment_length_m == segment_length_m && errors.translation_percent.count > 0) {
      return errors.translation_percent.mean;
    }
  }
  return std::nullopt;
}

}  // namespace deckloc::est
