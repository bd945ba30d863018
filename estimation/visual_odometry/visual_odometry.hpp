#pragma once
// Stereo visual odometry of paper §3.1: per frame, ORB features on both images, stereo matches
// along rows, then tracking against the local map (the points of a sliding window of keyframes):
// constant-velocity prediction, projection-guided search, motion-only optimisation of eqs. 10-11
// with chi-square outlier rejection, a second search and optimisation around the optimised pose;
// keyframes when the covisibility with the reference keyframe drops. The caller owns the images
// and the clock; this class holds no threads and does no I/O. Local bundle adjustment (eq. 12)
// is a separate pure function (local_bundle_adjustment.hpp) fed by local_ba_problem() and
// applied with apply_local_ba(), so the service can run it on another thread.
#include <optional>

#include <Eigen/Geometry>

#include "estimation/visual_odometry/local_map.hpp"
#include "estimation/visual_odometry/projection_search.hpp"
#include "estimation/visual_odometry/stereo_frame.hpp"
#include "estimation/visual_odometry/tracking_health.hpp"
#include "estimation/visual_odometry/visual_odometry_config.hpp"

namespace deckloc::est::vo {

struct LocalBaProblem;
struct LocalBaResult;

struct VoFrameResult {
  int frame_index = 0;
  double stamp_s = 0.0;
  TrackingHealth health = TrackingHealth::kLost;
  TrackingReason reason = TrackingReason::kNone;
  // Pose of the left camera in the odometry's world frame (the first camera's frame, or the
  // frame of the last pose hint).
  Eigen::Isometry3d T_w_c = Eigen::Isometry3d::Identity();
  // Motion since the previous tracked frame and its covariance: right perturbation
  // [δθ (rad), δt (m)] of T_prev_curr (see se3_manifold.hpp), from the inverse of J^T J of the
  // pose optimisation; the map is held fixed, so map-point uncertainty is not included. Zero
  // covariance when the frame was not tracked (health lost or initialised).
  Eigen::Isometry3d T_prev_curr = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  int features = 0;        // left ORB features
  int stereo_points = 0;   // with a valid depth
  int matches = 0;         // map points matched before outlier rejection
  int inliers = 0;         // after
  double inlier_rms = 0.0; // whitened RMS residual of the inliers
  bool keyframe_inserted = false;
  // When a keyframe was inserted: motion since the previous keyframe.
  Eigen::Isometry3d T_prevkf_kf = Eigen::Isometry3d::Identity();
};

class VisualOdometry {
 public:
  VisualOdometry(const StereoIntrinsics& K, const VisualOdometryConfig& config = {});

  // Processes one rectified pair; stamps must increase (a repeated stamp predicts no motion).
  VoFrameResult process(const StereoFrameView& frame);

  // Re-initialises at an external pose (e.g. from the fusion): the map is dropped and the next
  // frame starts a new one at T_w_c.
  void reset_to(const Eigen::Isometry3d& T_w_c);

  // Local BA hand-off: a copy of the window's keyframes and points (bounded), and the way back.
  LocalBaProblem local_ba_problem() const;
  void apply_local_ba(const LocalBaResult& result);

  const LocalMap& map() const { return map_; }
  const StereoFrame& last_frame() const { return current_; }
  const VisualOdometryConfig& config() const { return config_; }

 private:
  bool frozen(const StereoFrameView& frame);
  void initialise(VoFrameResult& result);
  void insert_keyframe(const StereoFrame& frame, const FrameMatches& matches, double stamp_s);
  std::vector<PoseObservation> observations(const StereoFrame& frame, const FrameMatches& matches) const;

  StereoIntrinsics K_;
  VisualOdometryConfig config_;
  OrbExtractor extractor_;
  StereoMatcher matcher_;
  LocalMap map_;

  StereoFrame current_;
  OrbFeatures right_;
  FrameMatches matches_;
  std::vector<int> candidates_;
  // Decimated copies of the last pair, for the frozen-frame test.
  std::vector<std::uint8_t> last_left_, last_right_, sample_left_, sample_right_;
  cv::Size last_size_;

  bool initialised_ = false;
  std::optional<Eigen::Isometry3d> pose_hint_;
  Eigen::Isometry3d T_w_last_ = Eigen::Isometry3d::Identity();
  double last_stamp_s_ = 0.0;
  Eigen::Matrix<double, 6, 1> velocity_ = Eigen::Matrix<double, 6, 1>::Zero();  // [ω; v] per s, in camera
  int frame_index_ = -1;
  int reference_kf_ = -1;
  int frames_since_keyframe_ = 0;
};

}  // namespace deckloc::est::vo
