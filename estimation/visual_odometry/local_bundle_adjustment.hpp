#pragma once
// Local bundle adjustment (eq. 12): the poses of the newest keyframes K_L and the points P_L they
// see are optimised together by the robust stereo reprojection error; the older window keyframes
// K_F that also see those points contribute residuals but stay fixed (they also fix the gauge).
// A pure function over a copied, bounded problem, so the service can run it on a low-priority
// thread while tracking goes on; VisualOdometry::apply_local_ba() takes the result back and skips
// points evicted in the meantime (their generation changed).
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/visual_odometry/local_map.hpp"
#include "estimation/visual_odometry/stereo_camera.hpp"

namespace deckloc::est::vo {

struct LocalBaConfig {
  int local_keyframes = 4;   // newest keyframes optimised (K_L); the rest of the window is K_F
  int max_iterations = 10;
  int threads = 1;           // Ceres threads of the calling task
};

struct LocalBaKeyframe {
  int slot = -1;
  long sequence = 0;
  bool fixed = false;
  Eigen::Isometry3d T_w_c = Eigen::Isometry3d::Identity();
  std::vector<KeyframeObservation> observations;  // only those of points in the problem
};

struct LocalBaPoint {
  int slot = -1;
  std::uint32_t generation = 0;
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
};

// Where a problem was taken from, so that its result is applied to the map it was computed on
// (VisualOdometry::apply_local_ba): the map's version then (bumped whenever the map is replaced
// or a BA result is applied), and the sequence of the newest keyframe then - keyframes inserted
// later were tracked against the map before the BA and are carried along with its correction.
struct LocalBaSnapshot {
  std::uint64_t map_version = 0;
  long newest_sequence = -1;
};

struct LocalBaProblem {
  LocalBaSnapshot snapshot;
  StereoIntrinsics K;
  std::vector<LocalBaKeyframe> keyframes;
  std::vector<LocalBaPoint> points;
};

struct LocalBaResult {
  LocalBaSnapshot snapshot;                // of the problem solved
  std::vector<LocalBaKeyframe> keyframes;  // poses after (observations left empty)
  std::vector<LocalBaPoint> points;        // positions after
  std::vector<char> point_inlier;          // per point: no chi-square outlier observation left
  int observations = 0;
  int outlier_observations = 0;            // chi-square rejects after the solve
  double initial_rms = 0.0, final_rms = 0.0;  // whitened RMS residual before and after
  bool usable = false;
};

// Builds the problem from the map: K_L = the newest `config.local_keyframes` keyframes.
LocalBaProblem make_local_ba_problem(const LocalMap& map, const StereoIntrinsics& K, const LocalBaConfig& config);

LocalBaResult solve_local_ba(const LocalBaProblem& problem, const LocalBaConfig& config = {});

}  // namespace deckloc::est::vo
