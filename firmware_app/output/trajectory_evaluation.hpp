#pragma once
// One call from two trajectories to every accuracy figure deckloc reports: association counts,
// ATE (unaligned and SE(3)-aligned) and RPE per segment length. `deckloc eval` prints it; the
// service calls it at the end of a run to fill metrics.json. The math lives in
// estimation/evaluation/; this only strings the steps together.
#include <cstddef>
#include <optional>

#include "estimation/evaluation/absolute_trajectory_error.hpp"
#include "estimation/evaluation/association.hpp"
#include "estimation/evaluation/covariance_consistency.hpp"
#include "estimation/evaluation/relative_pose_error.hpp"
#include "estimation/evaluation/trajectory.hpp"

namespace deckloc::app {

// The segment length whose mean translation error is quoted as "drift per 10 m".
inline constexpr double kDriftSegmentLengthM = 10.0;

struct EvaluationOptions {
  est::AssociationConfig association;
  est::RelativePoseErrorConfig relative_pose_error;
};

struct EvaluationSummary {
  EvaluationOptions options;  // as used, so a report states how it was computed
  std::size_t gt_pose_count = 0;
  std::size_t est_pose_count = 0;
  est::AssociationCounts association;
  est::AbsoluteTrajectoryError ate;
  est::RelativePoseError rpe;
  // Mean RPE translation % over kDriftSegmentLengthM segments; empty when that length was not
  // among the options or the path was too short for one segment.
  std::optional<double> drift_percent_per_10m;
  // The estimate's reported uncertainty against its unaligned error, when one was given.
  std::optional<est::CovarianceConsistency> covariance_consistency;
};

// Throws std::invalid_argument for unordered trajectories or invalid options (see the configs).
// `uncertainty`, when given: what the estimator reported with its poses
// (covariance_consistency.hpp).
EvaluationSummary evaluate_trajectories(
    const est::Trajectory& ground_truth, const est::Trajectory& estimate,
    const EvaluationOptions& options = {},
    const std::vector<est::ReportedPoseUncertainty>* uncertainty = nullptr);

}  // namespace deckloc::app
