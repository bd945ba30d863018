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

// Fewer points cannot fix a rotation: Umeyama would return an arbitrary one. Note that collinear
// points (a straight taxi run) leave the rotation about that line undetermined as well; the aligned
// position error is still the true minimum, but the aligned rotation error is then not meaningful.
inline constexpr std::size_t kMinPosesForAlignment = 3;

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
  // The alignment: maps points of the estimate's world frame into the ground-truth world frame.
  Eigen::Isometry3d T_gt_est = Eigen::Isometry3d::Identity();
};

AbsoluteTrajectoryError compute_absolute_trajectory_error(const std::vector<AssociatedPose>& pairs);

}  // namespace deckloc::est
