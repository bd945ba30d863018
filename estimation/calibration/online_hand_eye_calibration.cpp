#include "estimation/calibration/online_hand_eye_calibration.hpp"

#include <algorithm>
#include <cstdlib>

#include "estimation/calibration/calibration_fusion.hpp"

namespace deckloc::est::calib {
namespace {

constexpr double kNsPerS = 1e9;

// The mount known to sp (m) in the camera's centre and sr (rad) in its orientation
// (mount_covariance()).
ExtrinsicEstimate mount_estimate(const Isometry3& T, double sp, double sr) {
  ExtrinsicEstimate e;
  e.T_camera_lidar = T;
  e.covariance = mount_covariance(T, sp, sr);
  e.valid = true;
  return e;
}

}  // namespace

OnlineHandEyeCalibration::OnlineHandEyeCalibration(const Isometry3& initial_T_camera_lidar,
                                                   const OnlineHandEyeConfig& config)
    : config_(config),
      window_(config.window_pairs),
      tracker_(mount_estimate(initial_T_camera_lidar, config.initial_translation_sigma_m,
                              config.initial_rotation_sigma_rad),
               config.tracker),
      step_detector_(config.mount_step),
      initial_tracker_(tracker_) {
  camera_.history.reserve(config_.history_capacity);
  lidar_.history.reserve(config_.history_capacity);
  window_pairs_.reserve(config_.window_pairs);
  recent_pairs_.reserve(config_.recent_change.pairs);
}

void OnlineHandEyeCalibration::restart() {
  for (Chain* chain : {&camera_, &lidar_}) {
    chain->history.clear();  // keeps its capacity
    chain->last_ns = 0;
    chain->started = false;
  }
  window_.clear();
  tracker_ = initial_tracker_;
  step_detector_.reset();
  pending_step_.reset();
  new_pairs_ = 0;
  newest_pair_ns_ = 0;
  recent_new_pairs_.fill(0);
  recent_next_ = new_pairs_of_current_ = 0;
  recent_out_of_gate_run_ = 0;
}

void OnlineHandEyeCalibration::add_camera_motion(std::int64_t from_ns, std::int64_t to_ns, const Isometry3& T,
                                                 bool usable) {
  ++counters_.camera_motions;
  add_motion(camera_, from_ns, to_ns, T, usable);
}

void OnlineHandEyeCalibration::add_lidar_motion(std::int64_t from_ns, std::int64_t to_ns, const Isometry3& T,
                                                bool usable) {
  ++counters_.lidar_motions;
  add_motion(lidar_, from_ns, to_ns, T, usable);
}

void OnlineHandEyeCalibration::add_motion(Chain& chain, std::int64_t from_ns, std::int64_t to_ns, const Isometry3& T,
                                          bool usable) {
  if (!usable || to_ns <= from_ns) {
    if (chain.started) ++counters_.chain_breaks;
    chain.history.clear();
    chain.started = false;
    return;
  }
  const auto tolerance_ns = static_cast<std::int64_t>(config_.chain_tolerance_s * kNsPerS);
  if (!chain.started || std::llabs(from_ns - chain.last_ns) > tolerance_ns) {
    // A new chain: its world is the sensor's frame at from_ns.
    if (chain.started) ++counters_.chain_breaks;
    chain.history.clear();
    append(chain, StampedPose{from_ns, Isometry3::Identity()});
    chain.started = true;
  }
  append(chain, StampedPose{to_ns, chain.history.back().T_world_sensor * T});
  chain.last_ns = to_ns;
}

void OnlineHandEyeCalibration::append(Chain& chain, const StampedPose& pose) {
  if (chain.history.size() == config_.history_capacity) {
    chain.history.erase(chain.history.begin());
    ++counters_.history_dropped;
  }
  chain.history.push_back(pose);
}

void OnlineHandEyeCalibration::cut_pairs() {
  if (camera_.history.size() < 2 || lidar_.history.size() < 2) return;
  const std::vector<MotionPair> pairs = make_motion_pairs(camera_.history, lidar_.history, config_.pairing);
  if (pairs.empty()) return;
  for (const MotionPair& p : pairs) {
    window_.push(p);
    if (pending_step_) {
      ++pending_step_->pairs_after;
    } else if (std::optional<MountStep> step =
                   step_detector_.add(p, tracker_.state().estimate.T_camera_lidar)) {
      pending_step_ = step;
    }
  }
  new_pairs_ += pairs.size();
  counters_.pairs_cut += pairs.size();
  // The last pair's end starts the next pair: keep the lidar poses from it on, and the camera
  // poses from the one at or before it (it brackets the interpolation there).
  const std::int64_t t1 = pairs.back().t1_ns;
  newest_pair_ns_ = t1;
  auto& lh = lidar_.history;
  lh.erase(lh.begin(), std::lower_bound(lh.begin(), lh.end(), t1,
                                        [](const StampedPose& p, std::int64_t t) { return p.t_ns < t; }));
  auto& ch = camera_.history;
  auto after = std::upper_bound(ch.begin(), ch.end(), t1,
                                [](std::int64_t t, const StampedPose& p) { return t < p.t_ns; });
  if (after != ch.begin()) ch.erase(ch.begin(), after - 1);
}

void OnlineHandEyeCalibration::remember_new_pairs(std::size_t n) {
  recent_new_pairs_[recent_next_] = n;
  recent_next_ = (recent_next_ + 1) % recent_new_pairs_.size();
}

std::size_t OnlineHandEyeCalibration::recent_new_pairs(std::size_t solves) const {
  // The current solve's pairs (not yet remembered) and those of the solves before it.
  std::size_t n = new_pairs_of_current_;
  for (std::size_t k = 1; k < std::min(solves, recent_new_pairs_.size() + 1); ++k) {
    n += recent_new_pairs_[(recent_next_ + recent_new_pairs_.size() - k) % recent_new_pairs_.size()];
  }
  return n;
}

OnlineHandEyeUpdate OnlineHandEyeCalibration::begin_update() {
  // The pairs cut since the previous update belong to this one (recent_new_pairs() counts them
  // until remember_new_pairs() files them).
  OnlineHandEyeUpdate u;
  u.pairs = window_.size();
  u.new_pairs = new_pairs_;
  u.newest_pair_ns = newest_pair_ns_;
  new_pairs_of_current_ = new_pairs_;
  new_pairs_ = 0;
  return u;
}

OnlineHandEyeUpdate OnlineHandEyeCalibration::take_mount_step() {
  // The pairs before the step saw the old mount: the window keeps those after it, and the tracker
  // restarts at the stepped mount (the window's next solves refine it as pairs come in).
  const MountStep step = *pending_step_;
  pending_step_.reset();
  ++counters_.mount_steps;
  window_.keep_latest(step.pairs_after);
  OnlineHandEyeUpdate u = begin_update();
  u.mount_step = step;
  u.hand_eye.T_camera_lidar = step.T_camera_lidar;  // not ok: no window solve ran
  u.measurement = mount_estimate(step.T_camera_lidar, config_.mount_step_translation_sigma_m,
                                 config_.mount_step_rotation_sigma_rad);
  u.state = tracker_.restart_at_change(u.measurement);
  recent_out_of_gate_run_ = 0;
  remember_new_pairs(u.new_pairs);
  return u;
}

std::optional<OnlineHandEyeUpdate> OnlineHandEyeCalibration::solve() {
  cut_pairs();
  if (pending_step_) return take_mount_step();
  const auto min_pairs = static_cast<std::size_t>(std::max(config_.hand_eye.min_pairs, 1));
  if (window_.size() < min_pairs || new_pairs_ < std::max<std::size_t>(config_.min_new_pairs, 1)) return std::nullopt;
  OnlineHandEyeUpdate u = begin_update();
  window_.copy_to(window_pairs_);
  ++counters_.solves;
  u.hand_eye = calibrate_hand_eye(window_pairs_, tracker_.state().estimate.T_camera_lidar, config_.hand_eye);
  u.measurement = estimate_of(u.hand_eye);
  if (!u.hand_eye.ok()) ++counters_.failed_solves;
  // Successive solves share most of their pairs, so the tracker's covariance, which takes them as
  // independent, is optimistic by up to window / new pairs; scaling each solve's covariance by
  // that factor (config overlap_scaling) keeps it honest but makes the tracker creep.
  if (config_.overlap_scaling) {
    u.measurement.covariance *= std::max(1.0, static_cast<double>(u.pairs) / static_cast<double>(u.new_pairs));
  }
  u.measurement = hold_unobserved_directions(u.measurement, u.hand_eye.observability,
                                             config_.unobserved_hold, &u.held);
  const auto confirmations = std::max(config_.tracker.change_confirmations, 1);
  u.recent = test_recent_pairs(window_pairs_, u.hand_eye, config_.hand_eye, config_.recent_change, recent_pairs_);
  recent_out_of_gate_run_ = u.recent.out_of_gate ? recent_out_of_gate_run_ + 1 : 0;
  if (recent_out_of_gate_run_ >= confirmations) {
    // The newest pairs no longer fit the rest of the window: the mount moved within them. The older
    // pairs saw the old mount; the estimate starts again from a full solve over the newest pairs,
    // from their rotation-only fit.
    recent_out_of_gate_run_ = 0;
    window_.keep_latest(config_.recent_change.pairs);
    window_.copy_to(window_pairs_);
    u.recent_change = true;
    u.pairs = window_.size();
    u.hand_eye = calibrate_hand_eye(window_pairs_, u.recent.recent_fit.T_camera_lidar, config_.hand_eye);
    if (!u.hand_eye.ok()) {
      ++counters_.failed_solves;
      u.hand_eye = u.recent.recent_fit;
    }
    u.measurement = estimate_of(u.hand_eye);
    u.state = tracker_.restart_at_change(u.measurement);
    remember_new_pairs(u.new_pairs);
    return u;
  }
  const std::int64_t changes_before = tracker_.state().changes_detected;
  u.state = tracker_.update(u.measurement);
  if (u.state.changes_detected > changes_before) {
    // The mount moved: the pairs from before the first out-of-gate solve describe the old mount
    // and would hold the next solves between the two. Keep those of the confirming solves only.
    window_.keep_latest(recent_new_pairs(static_cast<std::size_t>(confirmations)));
  }
  remember_new_pairs(u.new_pairs);
  return u;
}

}  // namespace deckloc::est::calib
