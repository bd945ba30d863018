#pragma once
// Relative pose error (RPE) over fixed travelled distances, as the KITTI odometry devkit defines
// it: from each start pose, take the first later pose whose ground-truth path length from the start
// is at least the segment length; compare the estimate's relative motion over that segment with
// the ground truth's. The error transform E = (gt_i^-1 gt_j)^-1 (est_i^-1 est_j) gives
//   translation error = |t(E)| / segment length, in percent, and
//   rotation error    = angle(E) / segment length, in deg/m.
// Unlike ATE this is blind to the starting offset and measures drift: "drift per 10 m" is the mean
// translation percentage over 10 m segments.
//
// One deliberate deviation: the devkit divides by the nominal segment length; here the divisor is
// the actual ground-truth path length of the segment, which overshoots the nominal length by up to
// one frame's travel (5 % on a 10 m segment at 5 m/s and 10 Hz). With the actual length a pure
// 1 % scale error reads 1 %, whatever the frame spacing.
#include <cstddef>
#include <optional>
#include <vector>

#include "estimation/evaluation/association.hpp"
#include "estimation/evaluation/error_statistics.hpp"

namespace deckloc::est {

struct RelativePoseErrorConfig {
  // Path lengths over which drift is measured, metres, each > 0. The devkit's 100..800 m suit
  // road driving; a deck taxi run is a few hundred metres at most, and deckloc states its drift
  // per 10 m.
  std::vector<double> segment_lengths_m{10.0};
  // Start a segment at every start_step-th associated pose (>= 1). The devkit uses every 10th
  // frame to save time; the search here is linear in the number of poses, so every pose can
  // start a segment and the statistics use all the data.
  std::size_t start_step = 1;
};

struct SegmentLengthErrors {
  double segment_length_m = 0.0;
  ErrorStatistics translation_percent;  // count = number of segments found
  ErrorStatistics rotation_deg_per_m;
};

struct RelativePoseError {
  double gt_path_length_m = 0.0;  // of the associated ground truth; segments longer find none
  std::vector<SegmentLengthErrors> per_length;  // in config order
};

// `pairs` in time order, as associate_by_time returns them. Throws std::invalid_argument for a
// non-positive segment length or a zero start_step.
RelativePoseError compute_relative_pose_error(const std::vector<AssociatedPose>& pairs,
                                              const RelativePoseErrorConfig& config = {});

// Mean translation percentage over segments of exactly `segment_length_m`; empty when that
// length was not evaluated or found no segment.
std::optional<double> mean_translation_percent(const RelativePoseError& rpe,
                                               double segment_length_m);

}  // namespace deckloc::est
