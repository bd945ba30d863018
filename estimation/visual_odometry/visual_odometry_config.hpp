#pragma once
// Every tunable of the stereo visual odometry with its default. Defaults suit the deck camera
// (1920x1080, 7 cm baseline, fx ~2730 px) and KITTI (1241x376, 54 cm, fx ~718 px) alike; pixel
// windows are on level 0 and scale with the keypoint's pyramid level.
#include "estimation/visual_odometry/local_bundle_adjustment.hpp"
#include "estimation/visual_odometry/orb_extractor.hpp"
#include "estimation/visual_odometry/pose_optimizer.hpp"
#include "estimation/visual_odometry/stereo_matcher.hpp"

namespace deckloc::est::vo {

struct ProjectionSearchConfig {
  double radius_px = 15.0;        // first search window around the constant-velocity prediction
  double wide_radius_px = 40.0;   // retried when the first search finds too few matches
  int min_matches_before_widening = 40;
  // Or when fewer pose inliers than this came out of the first window's matches (then searched
  // again, wide, from scratch: the first matches were mostly chance ones).
  int min_inliers_before_widening = 60;
  double refine_radius_px = 4.0;  // second search, around the projection of the optimised pose
  int max_hamming = 90;           // of 256 bits (ORB-SLAM2 TH_HIGH = 100)
  double ratio = 0.9;             // best < ratio * second best
};

// The constant-velocity motion model (paper §3.1) and how it bridges untracked frames.
struct MotionModelConfig {
  // Gaps up to this long are predicted with the last frame-to-frame velocity; longer ones (a
  // frozen camera, night, a loss) with the velocity smoothed over smoothing_time_s, which
  // averages the airframe's shake (several Hz) out of the taxiing motion.
  double short_gap_s = 0.1;       // 3 frames at 30 Hz
  double smoothing_time_s = 1.0;  // time constant of the exponential smoothing
};

struct HealthConfig {
  int lost_min_stereo_points = 30;   // fewer stereo features: lost (low texture)
  int weak_min_stereo_points = 120;  // fewer: weak (low texture)
  int lost_min_inliers = 20;         // fewer pose inliers: lost
  int weak_min_inliers = 60;         // fewer: weak
  double weak_max_inlier_rms = 1.2;  // whitened RMS residual (sigma units) above this: weak
  double weak_max_outlier_ratio = 0.6;  // outliers / matches above this: weak (high residual)
};

struct KeyframeConfig {
  // A keyframe when the inliers drop below this fraction of those of the first frame tracked
  // against the current reference keyframe (covisibility drop, ORB-SLAM2 uses 0.9 of a
  // reference count filtered by observations).
  double covisibility_ratio = 0.7;
  int max_frames_between = 30;      // and at least once a second at 30 Hz
  int min_frames_between = 1;
  int max_new_points = 1000;        // stereo points promoted per keyframe
  double max_new_point_depth_m = 60.0;
  // A map point projected into at least cull_min_visible frames and matched as an inlier in
  // fewer than this fraction of them is no longer searched.
  int cull_min_visible = 6;
  double cull_found_ratio = 0.25;
};

struct VisualOdometryConfig {
  OrbExtractorConfig orb;
  StereoMatcherConfig stereo;
  ProjectionSearchConfig search;
  PoseOptimizerConfig pose;
  MotionModelConfig motion;
  HealthConfig health;
  KeyframeConfig keyframe;
  LocalBaConfig local_ba;           // used by local_ba_problem()
  int grid_cell_px = 32;            // keypoint grid for the projection search
  // Bounded pools, allocated at construction: the local map is the points of the last
  // `max_keyframes` keyframes (a sliding window; the oldest keyframe and its points leave it).
  int max_keyframes = 8;
  int max_map_points = 8 * 1000;
};

}  // namespace deckloc::est::vo
