#pragma once
// Time alignment of two odometries for hand-eye calibration: one odometry's poses interpolated to
// the other's stamps, and the relative-motion pairs cut from the aligned sequences.
#include <cstdint>
#include <optional>
#include <vector>

#include "estimation/calibration/hand_eye_config.hpp"
#include "estimation/calibration/motion_pair.hpp"
#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::est::calib {

struct StampedPose {
  std::int64_t t_ns = 0;
  Isometry3 T_world_sensor = Isometry3::Identity();
};

// The pose at `t_ns` on the geodesic of SO(3) x R^3 between the two neighbouring samples of
// `poses` (sorted by time): rotation by slerp, translation linearly. Over the 33-100 ms between
// odometry samples this differs from the SE(3) screw geodesic by far less than odometry noise,
// and it keeps translation independent of the rotation's sign conventions. nullopt when t_ns is
// outside the samples or the bracketing samples are more than `max_gap_s` apart.
std::optional<Isometry3> interpolate_pose(const std::vector<StampedPose>& poses, std::int64_t t_ns,
                                          double max_gap_s);

// Interpolates the camera poses to each lidar stamp (the lidar is the slower sensor on the deck),
// then cuts consecutive motions spanning at least config.min_span_s: A from the camera, B from
// the lidar, both between the same two lidar stamps. Stamps where the camera cannot be
// interpolated break the chain (no pair spans a gap).
std::vector<MotionPair> make_motion_pairs(const std::vector<StampedPose>& camera_poses,
                                          const std::vector<StampedPose>& lidar_poses,
                                          const MotionPairingConfig& config = {});

}  // namespace deckloc::est::calib
