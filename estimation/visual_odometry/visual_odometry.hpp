#pragma once
// Stereo visual odometry of paper §3.1: per frame, ORB features on both images, stereo matches
// along rows, then tracking against the local map (the points of a sliding window of keyframes):
// constant-velocity prediction, projection-guided search, motion-only optimisation of eqs. 10-11
// with chi-square outlier rejection, a second search and optimisation around the optimised pose;
// keyframes when the covisibility with the reference keyframe drops. The caller owns the images
// and the clock; this class holds no threads and does no I/O. Local bundle adjustment (eq. 12)
// is a separate pure function (local_bundle_adjustment.hpp) fed by local_ba_problem() and
// applied with apply_local_ba(), so the service can run it on another thread.
#include <cstdint>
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
  // Capture time of the pose T_prev_curr starts from: the last frame that moved the odometry's
  // state (tracked, coasted when lost, or initialised), not necessarily the previous frame - a
  // frozen or textureless stretch in between changes nothing.
  double prev_stamp_s = 0.0;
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

// What apply_local_ba() did with a result.
enum class LocalBaOutcome {
  kApplied,
  kUnusable,  // the solver gave no usable solution: the map is unchanged
  kStale,     // computed on a map that has been replaced or adjusted since: dropped
};

class VisualOdometry {
 public:
  VisualOdometry(const StereoIntrinsics& K, const VisualOdometryConfig& config = {});

  // Processes one rectified pair; stamps must increase (a repeated stamp predicts no motion).
  VoFrameResult process(const StereoFrameView& frame);

  // Re-initialises at an external pose (e.g. from the fusion): the map is dropped and the next
  // frame starts a new one at T_w_c.
  void reset_to(const Eigen::Isometry3d& T_w_c);

  // Local BA hand-off, so that the BA can run elsewhere while tracking goes on: a copy of the
  // window's keyframes and points (bounded by the pools), stamped with the map's version, and
  // the way back. A result is applied only to the map version it was computed on (one BA in
  // flight at a time, its result applied before the next problem is taken): keyframes and points
  // evicted meanwhile are skipped (slot sequence / generation changed), and keyframes inserted
  // after the snapshot, their new points and the tracking pose - all estimated against the map
  // before the BA - move with the correction of the newest adjusted keyframe, so the map stays
  // one rigid piece where the BA did not reach.
  LocalBaProblem local_ba_problem() const;
  LocalBaOutcome apply_local_ba(const LocalBaResult& result);
  std::uint64_t map_version() const { return map_version_; }

  const LocalMap& map() const { return map_; }
  const StereoFrame& last_frame() const { return current_; }
  const VisualOdometryConfig& config() const { return config_; }

 private:
  bool frozen(const StereoFrameView& frame);
  Eigen::Isometry3d predict(double stamp_s) const;
  void update_velocity(const Eigen::Isometry3d& T_prev_curr, double dt, bool smooth);
  void initialise(VoFrameResult& result, const Eigen::Isometry3d& T_pred);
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
  FrameMatches retry_matches_;  // the first window's matches while a wide search is tried
  std::vector<int> candidates_;
  // Every 8th row of the last pair, for the frozen-frame test.
  std::vector<std::uint8_t> last_left_, last_right_, sample_left_, sample_right_;
  cv::Size last_size_;

  std::uint64_t map_version_ = 0;  // see LocalBaSnapshot
  bool initialised_ = false;
  std::optional<Eigen::Isometry3d> pose_hint_;
  Eigen::Isometry3d T_w_last_ = Eigen::Isometry3d::Identity();
  // T_w_last_ as it was last reported (VoFrameResult::T_w_c). A local BA corrects T_w_last_ for
  // tracking but not this: the next T_prev_curr starts here, so that the motions compose to the
  // trajectory the odometry outputs, corrections included. Composed from T_w_last_ instead, they
  // left every correction out (nominal, 25 s: fused on the camera alone 0.033 m ATE against the
  // camera's own 0.020 m, drifting 8 cm along the deck from it).
  Eigen::Isometry3d T_w_reported_ = Eigen::Isometry3d::Identity();
  double last_stamp_s_ = 0.0;          // of the last frame that moved the state (see prev_stamp_s)
  double last_tracked_stamp_s_ = 0.0;  // of the last frame tracked ok against the map
  Eigen::Matrix<double, 6, 1> velocity_ = Eigen::Matrix<double, 6, 1>::Zero();  // [ω; v] per s, in camera
  Eigen::Matrix<double, 6, 1> smoothed_velocity_ = Eigen::Matrix<double, 6, 1>::Zero();  // see predict()
  bool has_smoothed_velocity_ = false;
  int frame_index_ = -1;
  int reference_kf_ = -1;
  int frames_since_keyframe_ = 0;
};

}  // namespace deckloc::est::vo
