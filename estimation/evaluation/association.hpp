#pragma once
// Pairs every estimate pose with the ground-truth pose at the same instant. Estimators and ground
// truth rarely sample at the same times (lidar 10 Hz, camera 30 Hz, gt at its own rate), so the gt
// pose is interpolated between its two neighbours when they are close in time, and otherwise the
// nearest gt pose is taken if it is close enough. Every estimate pose ends up either matched or
// counted as unmatched with the reason: none is dropped silently.
#include <cstddef>
#include <vector>

#include "estimation/evaluation/trajectory.hpp"

namespace deckloc::est {

struct AssociationConfig {
  // Interpolate (linear translation, slerp rotation) only when both bracketing gt poses are at
  // most this far from the estimate time. Ground truth at >= 10 Hz has neighbours <= 0.1 s apart,
  // so 0.2 s still bridges one dropped gt sample; across a longer gap interpolation would invent
  // motion that never happened (a taxiing aircraft turns within a second).
  double max_gap_s = 0.2;
  // Otherwise accept the nearest gt pose within this. 0.02 s is the default maximum timestamp
  // difference of the TUM RGB-D benchmark's association tool; at deck taxi speeds (< 10 m/s) it
  // bounds the timing-induced position error to < 0.2 m.
  double max_time_diff_s = 0.02;
};

// One estimate pose and the ground truth at its time.
struct AssociatedPose {
  double t;
  Eigen::Isometry3d gt_pose;   // T_gtworld_body, interpolated or nearest
  Eigen::Isometry3d est_pose;  // T_estworld_body, as given
};

struct AssociationCounts {
  std::size_t matched_interpolated = 0;
  std::size_t matched_nearest = 0;  // includes exact timestamp hits
  // Earlier than the first or later than the last gt pose: nothing to compare against.
  std::size_t unmatched_outside_gt_span = 0;
  // Inside the gt span, but the gt neighbours are too far apart to interpolate and neither is
  // within max_time_diff_s.
  std::size_t unmatched_no_gt_within_tolerance = 0;

  std::size_t matched() const { return matched_interpolated + matched_nearest; }
  std::size_t unmatched() const {
    return unmatched_outside_gt_span + unmatched_no_gt_within_tolerance;
  }
};

struct Association {
  std::vector<AssociatedPose> pairs;  // in estimate order
  AssociationCounts counts;
};

// Both trajectories must be in non-decreasing time order (std::invalid_argument otherwise), as
// must the config tolerances be non-negative.
Association associate_by_time(const Trajectory& gt, const Trajectory& est,
                              const AssociationConfig& config = {});

}  // namespace deckloc::est
