#include "estimation/evaluation/absolute_trajectory_error.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Eigenvalues>

#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::est {
namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;

// Errors of every pair after mapping the estimate through T_gt_est (identity = unaligned).
AbsolutePoseErrors pose_errors(const std::vector<AssociatedPose>& pairs,
                               const Eigen::Isometry3d& T_gt_est) {
  std::vector<double> position_errors;
  std::vector<double> rotation_errors;
  position_errors.reserve(pairs.size());
  rotation_errors.reserve(pairs.size());

  AbsolutePoseErrors errors;
  errors.position_series_m.reserve(pairs.size());
  for (const AssociatedPose& pair : pairs) {
    const Eigen::Isometry3d est_in_gt = T_gt_est * pair.est_pose;
    const double position_error = (est_in_gt.translation() - pair.gt_pose.translation()).norm();
    const double rotation_error = rotation_angle(pair.gt_pose.inverse() * est_in_gt);
    position_errors.push_back(position_error);
    rotation_errors.push_back(rotation_error * kDegreesPerRadian);
    errors.position_series_m.push_back({pair.t, position_error});
  }
  errors.position_m = summarize_errors(std::move(position_errors));
  errors.rotation_deg = summarize_errors(std::move(rotation_errors));
  return errors;
}

// Least-squares rigid transform taking estimate positions onto ground-truth positions.
Eigen::Isometry3d align_positions(const std::vector<AssociatedPose>& pairs) {
  const auto n = static_cast<Eigen::Index>(pairs.size());
  Eigen::Matrix3Xd est_positions(3, n);
  Eigen::Matrix3Xd gt_positions(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    est_positions.col(i) = pairs[static_cast<std::size_t>(i)].est_pose.translation();
    gt_positions.col(i) = pairs[static_cast<std::size_t>(i)].gt_pose.translation();
  }
  const Eigen::Matrix4d T = Eigen::umeyama(est_positions, gt_positions, /*with_scaling=*/false);
  return Eigen::Isometry3d(T);
}

// RMS distance of the ground-truth positions from their principal line (through their centroid).
double spread_about_principal_line(const std::vector<AssociatedPose>& pairs) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const AssociatedPose& p : pairs) mean += p.gt_pose.translation();
  mean /= static_cast<double>(pairs.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const AssociatedPose& p : pairs) {
    const Eigen::Vector3d d = p.gt_pose.translation() - mean;
    scatter += d * d.transpose();
  }
  scatter /= static_cast<double>(pairs.size());
  const Eigen::Vector3d eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();  // ascending
  return std::sqrt(std::max(0.0, eigenvalues(0) + eigenvalues(1)));
}

}  // namespace

AbsoluteTrajectoryError compute_absolute_trajectory_error(
    const std::vector<AssociatedPose>& pairs) {
  AbsoluteTrajectoryError ate;
  ate.unaligned = pose_errors(pairs, Eigen::Isometry3d::Identity());
  if (pairs.size() >= kMinPosesForAlignment) {
    ate.T_gt_est = align_positions(pairs);
    ate.alignment_valid = true;
    ate.aligned = pose_errors(pairs, ate.T_gt_est);
    const double spread = spread_about_principal_line(pairs);
    ate.rotation_about_path_determined =
        spread > 0 && ate.aligned.position_m.rmse <= kMaxAlignmentRollSigmaRad * spread;
    if (!ate.rotation_about_path_determined) ate.aligned.rotation_deg = ErrorStatistics{};
  }
  return ate;
}

}  // namespace deckloc::est
