#include "firmware_app/output/trajectory_evaluation.hpp"

namespace deckloc::app {

EvaluationSummary evaluate_trajectories(
    const est::Trajectory& ground_truth, const est::Trajectory& estimate,
    const EvaluationOptions& options,
    const std::vector<est::ReportedPoseUncertainty>* uncertainty) {
  const est::Association association =
      est::associate_by_time(ground_truth, estimate, options.association);

  EvaluationSummary summary;
  summary.options = options;
  summary.gt_pose_count = ground_truth.size();
  summary.est_pose_count = estimate.size();
  summary.association = association.counts;
  summary.ate = est::compute_absolute_trajectory_error(association.pairs);
  summary.rpe = est::compute_relative_pose_error(association.pairs, options.relative_pose_error);
  summary.drift_percent_per_10m = est::mean_translation_percent(summary.rpe, kDriftSegmentLengthM);
  if (uncertainty != nullptr)
    summary.covariance_consistency = est::covariance_consistency(association.pairs, *uncertainty);
  return summary;
}

}  // namespace deckloc::app
