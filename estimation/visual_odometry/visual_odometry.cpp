#include "estimation/visual_odometry/visual_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>

#include "estimation/visual_odometry/local_bundle_adjustment.hpp"

namespace deckloc::est::vo {
namespace {

// Constant-velocity model: the motion over dt of a body-frame twist-like [ω; v] per second
// (rotation vector and translation, decoupled; exact enough over one frame).
Eigen::Isometry3d motion_over(const Eigen::Matrix<double, 6, 1>& velocity, double dt) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = velocity.head<3>() * dt;
  if (w.norm() > 1e-12) T.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  T.translation() = velocity.tail<3>() * dt;
  return T;
}

Eigen::Matrix<double, 6, 1> velocity_of(const Eigen::Isometry3d& T_prev_curr, double dt) {
  const Eigen::AngleAxisd aa(T_prev_curr.linear());
  Eigen::Matrix<double, 6, 1> v;
  v.head<3>() = aa.axis() * aa.angle() / dt;
  v.tail<3>() = T_prev_curr.translation() / dt;
  return v;
}

// Every 8th row of an image, copied whole: enough to tell a repeated frame, whose pixels are all
// identical, from a new one, whose sensor noise alone changes nearly every pixel, at 1/8 of the
// cost of keeping the whole image. Whole rows are contiguous, so the copy and the comparison
// are memcpy / memcmp: 0.02 ms for a 1080p pair, against 0.17 ms for the pixel-by-pixel 1/16
// sample this replaced (measured, -O2).
constexpr int kFrozenRowStep = 8;

void sample_rows(const cv::Mat& image, std::vector<std::uint8_t>& out) {
  const std::size_t cols = static_cast<std::size_t>(image.cols);
  out.resize(static_cast<std::size_t>((image.rows + kFrozenRowStep - 1) / kFrozenRowStep) * cols);
  std::uint8_t* dst = out.data();
  for (int y = 0; y < image.rows; y += kFrozenRowStep, dst += cols) std::memcpy(dst, image.ptr<std::uint8_t>(y), cols);
}

}  // namespace

VisualOdometry::VisualOdometry(const StereoIntrinsics& K, const VisualOdometryConfig& config)
    : K_(K),
      config_(config),
      extractor_(config.orb),
      matcher_(config.stereo),
      map_(config.max_keyframes, config.max_map_points) {
  if (!K_.valid()) throw std::invalid_argument("VisualOdometry: fx, fy and baseline must be positive");
  candidates_.reserve(static_cast<std::size_t>(config.max_map_points));
}

void VisualOdometry::reset_to(const Eigen::Isometry3d& T_w_c) {
  pose_hint_ = T_w_c;
  initialised_ = false;
}

bool VisualOdometry::frozen(const StereoFrameView& frame) {
  sample_rows(frame.left, sample_left_);
  sample_rows(frame.right, sample_right_);
  const bool same = frame.left.size() == last_size_ && sample_left_ == last_left_ && sample_right_ == last_right_;
  last_size_ = frame.left.size();
  std::swap(sample_left_, last_left_);
  std::swap(sample_right_, last_right_);
  return same;
}

std::vector<PoseObservation> VisualOdometry::observations(const StereoFrame& frame,
                                                          const FrameMatches& matches) const {
  std::vector<PoseObservation> obs;
  obs.reserve(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const int p = matches.point[i];
    if (p == kNoMapPoint) continue;
    const cv::KeyPoint& k = frame.left.keypoints[i];
    PoseObservation o;
    o.point_w = map_.point(p).p_w;
    o.u = k.pt.x;
    o.v = k.pt.y;
    o.u_right = frame.has_depth(i) ? frame.u_right[i] : -1.0;
    o.sigma_px = frame.left.level_scale[static_cast<std::size_t>(k.octave)];
    obs.push_back(o);
  }
  return obs;
}

void VisualOdometry::insert_keyframe(const StereoFrame& frame, const FrameMatches& matches, double stamp_s) {
  const int slot = map_.add_keyframe();
  Keyframe& kf = map_.keyframe(slot);
  kf.T_w_c = T_w_last_;
  kf.frame_index = frame_index_;
  kf.stamp_s = stamp_s;
  auto observe = [&](std::size_t i, int p) {
    const cv::KeyPoint& k = frame.left.keypoints[i];
    KeyframeObservation o;
    o.point = p;
    o.generation = map_.point(p).generation;
    o.u = k.pt.x;
    o.v = k.pt.y;
    o.u_right = frame.has_depth(i) ? frame.u_right[i] : -1.0;
    o.sigma_px = frame.left.level_scale[static_cast<std::size_t>(k.octave)];
    kf.observations.push_back(o);
  };
  for (std::size_t i = 0; i < frame.size(); ++i)
    if (matches.point[i] != kNoMapPoint && map_.valid(matches.point[i], matches.generation[i]))
      observe(i, matches.point[i]);
  // New points from the unmatched stereo features, nearest first (best depth).
  std::vector<int> fresh;
  for (std::size_t i = 0; i < frame.size(); ++i)
    if (matches.point[i] == kNoMapPoint && frame.has_depth(i) &&
        frame.depth[i] <= config_.keyframe.max_new_point_depth_m)
      fresh.push_back(static_cast<int>(i));
  std::sort(fresh.begin(), fresh.end(), [&](int a, int b) {
    return frame.depth[static_cast<std::size_t>(a)] < frame.depth[static_cast<std::size_t>(b)];
  });
  if (static_cast<int>(fresh.size()) > config_.keyframe.max_new_points)
    fresh.resize(static_cast<std::size_t>(config_.keyframe.max_new_points));
  for (const int fi : fresh) {
    const std::size_t i = static_cast<std::size_t>(fi);
    const int p = map_.add_point(slot);
    if (p < 0) break;  // pool exhausted: the window is full of points already
    const cv::KeyPoint& k = frame.left.keypoints[i];
    MapPoint& mp = map_.point(p);
    const Eigen::Vector3d p_c = K_.back_project(k.pt.x, k.pt.y, frame.depth[i]);
    mp.p_w = T_w_last_ * p_c;
    std::memcpy(mp.descriptor.data(), frame.left.descriptors.ptr<std::uint8_t>(fi), 32);
    mp.octave = k.octave;
    mp.ref_distance_m = p_c.norm();
    observe(i, p);
  }
  reference_kf_ = slot;
  frames_since_keyframe_ = 0;
}

Eigen::Isometry3d VisualOdometry::predict(double stamp_s) const {
  // Over a frame or two the last frame-to-frame velocity predicts best (it follows the shake the
  // projection search must find); over a longer gap since the last tracked frame (frozen, dark or
  // lost frames) that velocity extrapolated would turn the shake into metres and degrees, so the
  // smoothed one carries on.
  const double dt = std::max(0.0, stamp_s - last_stamp_s_);
  const bool short_gap = stamp_s - last_tracked_stamp_s_ <= config_.motion.short_gap_s;  // since the last ok frame
  return T_w_last_ * motion_over(short_gap ? velocity_ : smoothed_velocity_, dt);
}

void VisualOdometry::update_velocity(const Eigen::Isometry3d& T_prev_curr, double dt, bool smooth) {
  if (dt <= 0.0) return;
  velocity_ = velocity_of(T_prev_curr, dt);
  if (!smooth) return;
  // Exponential smoothing with time constant tau: weight 1 - exp(-dt / tau) for the new sample.
  const double a = has_smoothed_velocity_ ? 1.0 - std::exp(-dt / config_.motion.smoothing_time_s) : 1.0;
  smoothed_velocity_ += a * (velocity_ - smoothed_velocity_);
  has_smoothed_velocity_ = true;
}

void VisualOdometry::initialise(VoFrameResult& r, const Eigen::Isometry3d& T_pred) {
  map_.clear();
  ++map_version_;  // a BA of the old map has nothing left to apply to
  const bool first = frame_index_ == 0 || (!pose_hint_ && reference_kf_ < 0);
  const bool hinted = pose_hint_.has_value();
  if (pose_hint_) {
    T_w_last_ = *pose_hint_;
    velocity_.setZero();  // unknown after a hint
    smoothed_velocity_.setZero();
    has_smoothed_velocity_ = false;
    pose_hint_.reset();
  } else {
    T_w_last_ = T_pred;  // after a loss: the new map starts where the motion model says we are
  }
  reference_kf_ = -1;
  matches_.reset(current_.size());
  insert_keyframe(current_, matches_, r.stamp_s);
  initialised_ = true;
  if (first || hinted) last_tracked_stamp_s_ = r.stamp_s;  // a known pose: nothing to bridge
  // A new map carries no motion yet. At the start or at a pose hint the pose is known (ok, weak);
  // after a loss it is dead-reckoned, so it stays lost until a frame is tracked against the map.
  r.health = first ? TrackingHealth::kOk : hinted ? TrackingHealth::kWeak : TrackingHealth::kLost;
  r.reason = TrackingReason::kInitialised;
  r.T_w_c = T_w_last_;
  T_w_reported_ = T_w_last_;
  r.keyframe_inserted = true;
}

VoFrameResult VisualOdometry::process(const StereoFrameView& frame) {
  VoFrameResult r;
  r.frame_index = ++frame_index_;
  r.stamp_s = frame.stamp_s;
  r.prev_stamp_s = last_stamp_s_;
  const double dt = std::max(0.0, frame.stamp_s - last_stamp_s_);
  const Eigen::Isometry3d T_pred = predict(frame.stamp_s);
  // Whatever happens to this frame, the pose reported is at least the prediction (or the hint),
  // so the trajectory coasts on with the motion instead of standing still and then jumping.
  r.T_w_c = pose_hint_ ? *pose_hint_ : T_pred;
  if (frame.left.empty() || frame.left.type() != CV_8UC1 || frame.right.size() != frame.left.size() ||
      frame.right.type() != CV_8UC1) {
    r.reason = TrackingReason::kBadInput;
    return r;
  }
  if (frozen(frame)) {
    // Nothing new to see: state untouched, so the next real frame predicts over the whole gap.
    r.reason = TrackingReason::kFrozenFrame;
    return r;
  }
  current_.width = frame.left.cols;
  current_.height = frame.left.rows;
  extractor_.extract(frame.left, current_.left);
  extractor_.extract(frame.right, right_);
  matcher_.match(K_, right_, current_);
  current_.build_grid(config_.grid_cell_px);
  r.features = static_cast<int>(current_.size());
  r.stereo_points = current_.stereo_count;
  const HealthConfig& hc = config_.health;

  if (!initialised_ || pose_hint_) {
    if (current_.stereo_count < hc.lost_min_stereo_points) {
      r.reason = TrackingReason::kLowTexture;
      return r;
    }
    initialise(r, T_pred);
    last_stamp_s_ = frame.stamp_s;
    return r;
  }

  if (current_.stereo_count < hc.lost_min_stereo_points) {
    r.reason = TrackingReason::kLowTexture;
    return r;  // keep the map: the next textured frame predicts from the last tracked one
  }

  // Local map: every point of the keyframe window, except those that keep failing to match
  // where they should be seen (wrong depth, a moving surface): ORB-SLAM2's found/visible test.
  candidates_.clear();
  const KeyframeConfig& kc = config_.keyframe;
  for (int k = 0; k < map_.keyframe_capacity(); ++k) {
    if (!map_.keyframe(k).used) continue;
    for (const int p : map_.keyframe(k).created_points) {
      const MapPoint& mp = map_.point(p);
      if (mp.visible >= kc.cull_min_visible && mp.found < kc.cull_found_ratio * mp.visible) continue;
      candidates_.push_back(p);
    }
  }
  const ProjectionSearchConfig& sc = config_.search;
  const auto search_wide_window = [&] {
    search_by_projection(map_, candidates_, current_, K_, T_pred, sc.wide_radius_px, sc, frame_index_, false,
                         matches_);
  };
  matches_.reset(current_.size());
  search_by_projection(map_, candidates_, current_, K_, T_pred, sc.radius_px, sc, frame_index_, true, matches_);
  const bool widened = matches_.count() < sc.min_matches_before_widening;
  if (widened) search_wide_window();

  // Pose (eq. 10), outliers out, then more matches around the optimised pose and once more.
  PoseEstimate est;
  std::vector<int> kp_of_obs;
  auto optimise = [&](const Eigen::Isometry3d& guess) {
    kp_of_obs.clear();
    for (std::size_t i = 0; i < current_.size(); ++i)
      if (matches_.point[i] != kNoMapPoint) kp_of_obs.push_back(static_cast<int>(i));
    const std::vector<PoseObservation> obs = observations(current_, matches_);
    est = optimize_pose(K_, obs, guess, config_.pose);
    for (std::size_t o = 0; o < obs.size(); ++o)
      if (!est.inlier[o]) matches_.point[static_cast<std::size_t>(kp_of_obs[o])] = kNoMapPoint;
    return static_cast<int>(obs.size());
  };
  int matched = optimise(T_pred);
  if (est.inliers < sc.min_inliers_before_widening && !widened) {
    // The first window held enough matches, but few agree on a pose: the prediction was off by
    // more than the window (a turn begins or ends, and the constant-velocity model lags the step
    // in yaw rate), so most of those matches were chance ones. Search again from scratch, wide,
    // and keep whichever pose more matches agree on.
    std::swap(matches_, retry_matches_);  // the first window's matches kept aside, not copied
    const PoseEstimate first = est;
    const int first_matched = matched;
    matches_.reset(current_.size());
    search_wide_window();
    matched = optimise(T_pred);
    if (est.inliers < first.inliers) {
      std::swap(matches_, retry_matches_);
      est = first;
      matched = first_matched;
    }
  }
  if (est.inliers >= hc.lost_min_inliers) {
    search_by_projection(map_, candidates_, current_, K_, est.T_w_c, sc.refine_radius_px, sc, frame_index_,
                         false, matches_);
    matched = std::max(matched, optimise(est.T_w_c));
  }
  r.matches = matched;
  r.inliers = est.inliers;
  r.inlier_rms = est.inlier_rms_px;

  if (est.inliers < hc.lost_min_inliers || !est.converged) {
    // Lost: coast on the prediction (no jump) and start a new map on the next frame.
    r.reason = TrackingReason::kFewInliers;
    T_w_last_ = T_pred;
    T_w_reported_ = T_pred;
    last_stamp_s_ = frame.stamp_s;
    initialised_ = false;
    return r;
  }
  for (std::size_t i = 0; i < current_.size(); ++i)
    if (matches_.point[i] != kNoMapPoint) ++map_.point(matches_.point[i]).found;

  r.health = TrackingHealth::kOk;
  if (current_.stereo_count < hc.weak_min_stereo_points) {
    r.health = TrackingHealth::kWeak;
    r.reason = TrackingReason::kLowTexture;
  } else if (est.inliers < hc.weak_min_inliers) {
    r.health = TrackingHealth::kWeak;
    r.reason = TrackingReason::kFewInliers;
  } else if (est.inlier_rms_px > hc.weak_max_inlier_rms ||
             1.0 - static_cast<double>(est.inliers) / std::max(1, matched) > hc.weak_max_outlier_ratio) {
    r.health = TrackingHealth::kWeak;
    r.reason = TrackingReason::kHighResidual;
  }

  r.T_prev_curr = T_w_reported_.inverse() * est.T_w_c;
  r.covariance = est.covariance;
  r.T_w_c = est.T_w_c;
  // Only a well-tracked frame teaches the motion model what to coast on: a weak one (a few noisy
  // night-time stereo points) moves the pose but would steer the dead-reckoning off course. The
  // velocity is the motion in the corrected map, without a BA's jump.
  const bool ok = r.health == TrackingHealth::kOk;
  update_velocity(T_w_last_.inverse() * est.T_w_c, dt, ok);
  if (ok) last_tracked_stamp_s_ = frame.stamp_s;
  T_w_last_ = est.T_w_c;
  T_w_reported_ = est.T_w_c;
  last_stamp_s_ = frame.stamp_s;

  // Keyframe when the covisibility with the reference keyframe drops.
  ++frames_since_keyframe_;
  Keyframe& ref = map_.keyframe(reference_kf_);
  if (ref.reference_inliers == 0) ref.reference_inliers = est.inliers;
  const bool drop = est.inliers < kc.covisibility_ratio * ref.reference_inliers;
  if (frames_since_keyframe_ >= kc.min_frames_between && (drop || frames_since_keyframe_ >= kc.max_frames_between)) {
    const Eigen::Isometry3d T_w_prevkf = ref.T_w_c;
    insert_keyframe(current_, matches_, frame.stamp_s);
    r.keyframe_inserted = true;
    r.T_prevkf_kf = T_w_prevkf.inverse() * T_w_last_;
  }
  return r;
}

LocalBaProblem VisualOdometry::local_ba_problem() const {
  LocalBaProblem problem = make_local_ba_problem(map_, K_, config_.local_ba);
  problem.snapshot.map_version = map_version_;
  for (int k = 0; k < map_.keyframe_capacity(); ++k)
    if (map_.keyframe(k).used) problem.snapshot.newest_sequence = std::max(problem.snapshot.newest_sequence, map_.keyframe(k).sequence);
  return problem;
}

LocalBaOutcome VisualOdometry::apply_local_ba(const LocalBaResult& result) {
  if (!result.usable) return LocalBaOutcome::kUnusable;
  if (result.snapshot.map_version != map_version_) return LocalBaOutcome::kStale;
  // The correction of the newest adjusted keyframe that still exists, T_after * T_before^-1 (the
  // map's pose is still the one the problem was taken with: only a BA result moves keyframes).
  Eigen::Isometry3d correction = Eigen::Isometry3d::Identity();
  long corrected_sequence = -1;
  for (const LocalBaKeyframe& k : result.keyframes) {
    if (k.fixed || k.slot < 0 || k.slot >= map_.keyframe_capacity()) continue;
    Keyframe& kf = map_.keyframe(k.slot);
    if (!kf.used || kf.sequence != k.sequence) continue;  // evicted while the BA ran
    if (k.sequence > corrected_sequence) {
      corrected_sequence = k.sequence;
      correction = k.T_w_c * kf.T_w_c.inverse();
    }
    kf.T_w_c = k.T_w_c;
  }
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    const LocalBaPoint& p = result.points[i];
    if (!map_.valid(p.slot, p.generation)) continue;  // evicted while the BA ran
    if (i < result.point_inlier.size() && result.point_inlier[i]) map_.point(p.slot).p_w = p.p_w;
  }
  // Keyframes inserted since the snapshot, with the points they created, and the tracking pose.
  for (int k = 0; k < map_.keyframe_capacity(); ++k) {
    Keyframe& kf = map_.keyframe(k);
    if (!kf.used || kf.sequence <= result.snapshot.newest_sequence) continue;
    kf.T_w_c = correction * kf.T_w_c;
    for (const int p : kf.created_points) map_.point(p).p_w = correction * map_.point(p).p_w;
  }
  T_w_last_ = correction * T_w_last_;
  ++map_version_;
  return LocalBaOutcome::kApplied;
}

}  // namespace deckloc::est::vo
