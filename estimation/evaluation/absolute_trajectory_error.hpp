#pragma once
// Absolute trajectory error (ATE) as defined by the TUM RGB-D benchmark: the distance between each
// estimated position and the ground-truth position at the same time, summarised over the run.
// It is reported twice:
//  - unaligned: in the frames as given. For deckloc both are the deck frame, so this is the error
//    the aircraft actually flies with, including any initial offset.
//  - aligned: after the rigid SE(3) transform (no scale, the lidar and stereo are metric) that
//    best maps the estimate onto the ground truth in the least-squares sense (Umeyama 1991, as the
//    benchmark does), which removes a constant frame offset and leaves the trajectory's shape
//    error.
// Rotation error is the angle of R_gt^T * R_est per pose, RMSE in degrees.
#include <cstddef>
#include <vector>

#include "estimation/evaluation/association.hpp"
#include "estimation/evaluation/error_statistics.hpp"

namespace deckloc::est {

// Fewer points cannot fix a rotation: Umeyama would return an arbitrary one.
inline constexpr std::size_t kMinPosesForAlignment = 3;
// Nearly collinear points (a straight taxi run) leave the alignment's rotation about their line
// nearly free as well: a roll of d_phi about it moves a point at distance d from the line by
// d * d_phi, so the positions pin it no better than (aligned position RMSE) / (RMS distance of the
// ground-truth positions from their principal line). Beyond this the aligned position error is
// still the true minimum, but the aligned rotation error is the free roll's (5.9 degrees on a 25 s
// straight run whose unaligned error is 0.09) and is not reported.
inline constexpr double kMaxAlignmentRollSigmaRad = 0.01;

// One value of a per-pose error series, for plots.
struct TrajectoryErrorSample {
  double t;
  double error;
};

struct AbsolutePoseErrors {
  ErrorStatistics position_m;
  ErrorStatistics rotation_deg;
  std::vector<TrajectoryErrorSample> position_series_m;  // one sample per associated pose
};

struct AbsoluteTrajectoryError {
  AbsolutePoseErrors unaligned;
  // Empty (count 0) when alignment_valid is false.
  AbsolutePoseErrors aligned;
  bool alignment_valid = false;  // at least kMinPosesForAlignment associated poses
  // The alignment's rotation about the path's principal line is pinned by the positions (see
  // kMaxAlignmentRollSigmaRad); when false, aligned.rotation_deg is empty (count 0).
  bool rotation_about_path_determined = false;
  // The alignment: maps points of the estimate's world frame into the ground-truth world frame.
  Eigen::Isometry3d T_gt_est = Eigen::Isometry3d::Identity();
};

AbsoluteTrajectoryError compute_absolute_trajectory_error(const std::vector<AssociatedPose>& pairs);

}  // namespace deckloc::est
