#include "estimation/fusion/fusion_estimator.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "estimation/fusion/odometry_error_model.hpp"

namespace deckloc::est::fusion {
namespace {

// Visual increments held for composing node intervals: several node intervals of 30 Hz frames.
constexpr std::size_t kVisualIncrements = 64;

// The motion `m` (over `from_dt`) scaled to an interval of `to_dt` at the same velocity.
Eigen::Isometry3d rescaled(const Eigen::Isometry3d& m, double from_dt, double to_dt) {
  if (from_dt <= 0) return Eigen::Isometry3d::Identity();
  return exp_of(log_of(m) * (to_dt / from_dt));
}

}  // namespace

const char* to_string(SensorVerdict v) {
  switch (v) {
    case SensorVerdict::kUsed: return "used";
    case SensorVerdict::kUsedPartly: return "used except its degenerate direction";
    case SensorVerdict::kNoData: return "no data for the interval";
    case SensorVerdict::kOwnHealth: return "its odometry reports lost or weak";
    case SensorVerdict::kMotionModel: return "motion-model test failed (eq. 17)";
    case SensorVerdict::kDisagreement: return "disagrees with the other sensor (chi-square gate)";
    case SensorVerdict::kGyroDisagreement: return "disagrees with the other sensor and the gyro";
    case SensorVerdict::kWindowDisagreement: return "disagrees with the other sensor over a window";
    case SensorVerdict::kRecovering: return "passing again, waiting out the re-admission hysteresis";
    case SensorVerdict::kUsedAlone: return "used alone although it failed the motion model";
  }
  return "?";
}

const char* to_string(Sensor s) { return s == Sensor::kCamera ? "camera" : "lidar"; }

FusionEstimator::FusionEstimator(const FusionConfig& config, const Eigen::Isometry3d& initial_pose,
                                 bool visual_expected, bool lidar_expected)
    : config_(config),
      initial_pose_(initial_pose),
      visual_expected_(visual_expected),
      lidar_expected_(lidar_expected),
      graph_(config),
      visual_(kVisualIncrements, config.stamp_tolerance_s),
      gates_{SensorGate(config.readmit_intervals), SensorGate(config.readmit_intervals)},
      window_(config.disagreement_window_intervals, config.disagreement_gate_z, 0.1 * config.degenerate_variance,
              config.visual_error, config.lidar_error),
      gyro_(config.gyro.capacity, config.gyro.max_gap_s),
      mount_step_(config.camera_mount_step) {}

void FusionEstimator::set_extrinsics(const Eigen::Isometry3d& T_body_camera, const Eigen::Isometry3d& T_body_lidar) {
  T_body_camera_ = T_body_camera;
  T_body_lidar_ = T_body_lidar;
  mount_step_.reset();
}

void FusionEstimator::restart_at(const Eigen::Isometry3d& T_deck_body) {
  initial_pose_ = T_deck_body;
  ++counters_.restarts;
  for (Trajectory& t : trajectories_) t = Trajectory{};
  gates_ = {SensorGate(config_.readmit_intervals), SensorGate(config_.readmit_intervals)};
  window_.clear();
  if (graph_.empty()) return;  // the first measurement starts the graph at the new pose
  // A new graph whose one node is the latest, at the new pose; the nodes waiting for visual
  // frames follow it as usual.
  graph_.start(graph_.stamp_of(graph_.latest()), T_deck_body,
               diagonal_covariance(config_.initial_sigma_translation_m, config_.initial_sigma_rotation_rad));
  // The prediction carries on from the new pose until the next node is solved.
  latest_.T_deck_body = T_deck_body;
}

void FusionEstimator::restart_after_pause(const Eigen::Isometry3d& T_deck_body) {
  restart_at(T_deck_body);
  graph_.clear();
  pending_head_ = pending_count_ = 0;
  visual_.discard_until(visual_latest_s_);
  have_motion_model_ = false;
  // A mount step on trial keeps its mount; its trial does not span the pause.
  mount_step_.reset();
}

void FusionEstimator::add(const OdometryMeasurement& m) {
  if (m.kind == MeasurementKind::kVisualFrame || m.kind == MeasurementKind::kVisualKeyframe) {
    add_visual(m);
  } else {
    add_lidar(m);
  }
  process_ready();
}

void FusionEstimator::add_gyro(const GyroSample& sample) {
  if (config_.gyro.enabled || config_.gyro_factor.enabled) gyro_.add(sample);
}

void FusionEstimator::add_visual(const OdometryMeasurement& m) {
  visual_latest_s_ = std::max(visual_latest_s_, m.to_s);
  visual_health_ = m.health;
  // Keyframe motions repeat the information of the frames they span; only frames are composed.
  if (!m.has_motion || m.kind != MeasurementKind::kVisualFrame) return;
  if (m.to_s - m.from_s > config_.max_visual_span_s) {
    ++counters_.visual_spans_rejected;
    return;
  }
  TimedMotion inc;
  inc.from_s = m.from_s;
  inc.to_s = m.to_s;
  inc.motion = to_body_frame(T_body_camera_, m.motion);
  inc.covariance = config_.visual_covariance_scale * covariance_to_body_frame(T_body_camera_, m.covariance);
  visual_.add(inc);
  if (graph_.empty() && !lidar_expected_) graph_.start(m.from_s, initial_pose_,
                                                       diagonal_covariance(config_.initial_sigma_translation_m,
                                                                           config_.initial_sigma_rotation_rad));
}

FusionEstimator::LidarCandidate FusionEstimator::lidar_candidate_of(const OdometryMeasurement& m) const {
  LidarCandidate c;
  c.present = m.has_motion && m.health != OdometryHealth::kLost;
  c.from_s = m.from_s;
  c.health = m.health;
  c.motion = to_body_frame(T_body_lidar_, m.motion);
  c.covariance = config_.lidar_covariance_scale * covariance_to_body_frame(T_body_lidar_, m.covariance);
  c.reported_covariance = c.covariance;
  if (m.health == OdometryHealth::kDegenerate && m.degenerate_direction.norm() > 0) {
    // Leave out only the degenerate direction: a huge variance along it, the rest as reported.
    const Vector6d u = direction_to_body_frame(T_body_lidar_, m.degenerate_direction).normalized();
    c.covariance += config_.degenerate_variance * u * u.transpose();
    c.degenerate = true;
    c.degenerate_direction = u;
    c.degenerate_direction_inertial = m.degenerate_direction_inertial;
  }
  return c;
}

void FusionEstimator::add_lidar(const OdometryMeasurement& m) {
  lidar_latest_s_ = std::max(lidar_latest_s_, m.to_s);
  const LidarCandidate c = lidar_candidate_of(m);
  if (graph_.empty()) {
    graph_.start(m.from_s, initial_pose_,
                 diagonal_covariance(config_.initial_sigma_translation_m, config_.initial_sigma_rotation_rad));
  }
  const bool is_map = m.kind == MeasurementKind::kLidarMap;
  if (is_map && (!config_.use_lidar_map_factors || !c.present)) return;
  // Either motion of a sweep opens its node (the lidar odometry sends the scan-to-map motion
  // first, so that a node solved at once still has its refined motion); the other attaches.
  for (std::size_t i = 0; i < pending_count_; ++i) {
    PendingNode& p = pending_[(pending_head_ + i) % pending_.size()];
    if (std::abs(p.stamp_s - m.to_s) <= config_.stamp_tolerance_s) {
      (is_map ? p.map : p.scan) = c;
      return;
    }
  }
  if (m.to_s <= graph_.stamp_of(graph_.latest()) + config_.stamp_tolerance_s) {
    // Its node is already solved. A scan-to-map motion over several intervals still enters while
    // the lidar is admitted (it counts from the next solve); a scan-to-scan motion is superseded.
    if (!is_map) return;
    const NodeId to = graph_.node_at(m.to_s, config_.stamp_tolerance_s);
    const NodeId from = graph_.node_at(m.from_s, config_.stamp_tolerance_s);
    if (to < 0 || from < 0) {
      ++counters_.factors_outside_window;
    } else if (gates_[1].admitted() && to - from > 1) {
      graph_.add_between(from, to, c.motion, c.covariance);
    }
    return;
  }
  if (pending_count_ > 0 &&
      m.to_s <= pending_[(pending_head_ + pending_count_ - 1) % pending_.size()].stamp_s + config_.stamp_tolerance_s) {
    return;
  }
  if (pending_count_ == pending_.size()) {  // cannot happen unless the visual stream stalls for long
    ++counters_.pending_overflow;
    PendingNode oldest = pending_[pending_head_];
    pending_head_ = (pending_head_ + 1) % pending_.size();
    --pending_count_;
    finalise(oldest);
  }
  PendingNode& p = pending_[(pending_head_ + pending_count_) % pending_.size()];
  p = PendingNode{};
  p.stamp_s = m.to_s;
  (is_map ? p.map : p.scan) = c;
  ++pending_count_;
}

bool FusionEstimator::next_ready(PendingNode& node) {
  if (graph_.empty()) return false;
  const double last = graph_.stamp_of(graph_.latest());
  const double next = last + config_.node_period_s;
  // A scan that is the next node (not one after a gap in the scans) waits for the visual frames.
  const bool scan_is_next = pending_count_ > 0 && pending_[pending_head_].stamp_s < next + 0.5 * config_.node_period_s;
  if (scan_is_next) {
    const PendingNode& p = pending_[pending_head_];
    const bool visual_done = !visual_expected_ || visual_latest_s_ >= p.stamp_s ||
                             lidar_latest_s_ - p.stamp_s >= config_.visual_wait_s;
    if (!visual_done) return false;
    pop_pending(node);
    return true;
  }
  // No scan for the next node: one from the visual odometry alone, once the lidar has had time to
  // deliver the scan (or has delivered a later one).
  const std::optional<double> covered = visual_.covered_until();
  const bool later_scan = pending_count_ > 0;
  // A gap in the scans that no visual frame fills (no camera, or none covering the next node by
  // visual_gap_wait_s): the scan after the gap is the next node, its motion spanning the gap.
  // Waiting for frames that never come stopped the fused output until the pending nodes
  // overflowed (a lidar-only run's 0.5 s dropout: no pose after it).
  if (later_scan && (!covered || *covered < next) &&
      (!visual_expected_ || lidar_latest_s_ - next >= config_.visual_gap_wait_s)) {
    pop_pending(node);
    return true;
  }
  const double wait = lidar_expected_ && !later_scan ? config_.visual_wait_s : 0.0;
  if (!covered || *covered < next + wait) return false;
  if (!later_scan && lidar_latest_s_ >= next - config_.stamp_tolerance_s) return false;
  node = PendingNode{};
  node.stamp_s = next;
  return true;
}

void FusionEstimator::pop_pending(PendingNode& node) {
  node = pending_[pending_head_];
  pending_head_ = (pending_head_ + 1) % pending_.size();
  --pending_count_;
}

void FusionEstimator::process_ready() {
  PendingNode node;
  while (next_ready(node)) finalise(node);
}

void FusionEstimator::finalise(const PendingNode& node) {
  const NodeId prev = graph_.latest();
  const double t_prev = graph_.stamp_of(prev);
  const double dt = node.stamp_s - t_prev;
  if (dt <= config_.stamp_tolerance_s) return;

  Candidate visual, lidar;
  const bool visual_healthy = visual_health_ != OdometryHealth::kLost &&
                              !(config_.visual_weak_is_failure && visual_health_ == OdometryHealth::kWeak);
  if (visual_healthy) {
    if (const std::optional<TimedMotion> v = visual_.between(t_prev, node.stamp_s)) {
      visual.present = true;
      visual.motion = v->motion;
      visual.covariance = visual.reported_covariance = v->covariance;
    }
  }
  // The lidar's motion over the interval: the scan-to-map result when it spans exactly this
  // interval (it is the scan-to-scan result refined against the map, so the two are not
  // independent and only one may enter), else the scan-to-scan result; a scan-to-map motion over
  // several intervals enters as a factor of its own below.
  const bool map_spans_interval = node.map.present && std::abs(node.map.from_s - t_prev) <= config_.stamp_tolerance_s;
  const LidarCandidate& interval = map_spans_interval ? node.map : node.scan;
  if (interval.present && std::abs(interval.from_s - t_prev) <= config_.stamp_tolerance_s) {
    lidar.present = true;
    lidar.motion = interval.motion;
    lidar.covariance = interval.covariance;
    lidar.reported_covariance = interval.reported_covariance;
    lidar.degenerate = interval.degenerate;
    lidar.degenerate_direction = interval.degenerate_direction;
    lidar.degenerate_direction_inertial = interval.degenerate_direction_inertial;
  } else if (interval.present) {
    ++counters_.factors_outside_window;  // its start is not the previous node (after a gap)
  }
  // An interval's motion errs by both ends' pose noise besides what the odometry reports.
  visual.tested_covariance = visual.covariance + 2.0 * pose_noise_of(0);
  lidar.tested_covariance = lidar.covariance + 2.0 * pose_noise_of(1);
  const Eigen::Isometry3d predicted = rescaled(last_interval_motion_, last_interval_s_, dt);
  if (have_motion_model_) {
    if (visual.present) visual.probability = motion_model_probability(visual.motion, predicted, config_.motion_model);
    if (lidar.present) lidar.probability = motion_model_probability(lidar.motion, predicted, config_.motion_model);
  }

  FusedPose out;
  out.stamp_s = node.stamp_s;
  const Candidate* candidates[kSensorCount] = {&visual, &lidar};
  for (int i = 0; i < kSensorCount; ++i) {
    out.sensors[i].measured = candidates[i]->present;
    out.sensors[i].motion = candidates[i]->motion;
    out.sensors[i].covariance = candidates[i]->tested_covariance;
  }
  decide(visual, lidar, interval.degenerate, t_prev, node.stamp_s, out);
  // The camera's mount, when the gyro showed it stepped (its motion there is out of the graph).
  const bool lidar_whole = out.sensors[1].measured && !interval.degenerate;
  // The gyro's rotation over the interval, once for the mount step and the rotation factor.
  const std::optional<Eigen::Matrix3d> R_gyro = gyro_.rotation_between(t_prev, node.stamp_s);
  GyroRotation gyro_interval;
  if (R_gyro) {
    gyro_interval.rotation = *R_gyro;
    gyro_interval.sigma = arbiter_gyro_sigma(dt);
  }
  const bool arbiter_gyro = config_.gyro.enabled && R_gyro;
  if (const std::optional<Eigen::Isometry3d> correction =
          mount_step_.update(out.sensors[0].verdict == SensorVerdict::kGyroDisagreement,
                             out.sensors[0].measured ? &out.sensors[0].motion : nullptr,
                             lidar_whole ? &out.sensors[1].motion : nullptr, out.sensors[0].covariance,
                             out.sensors[1].covariance, out.camera_mount_event, arbiter_gyro ? &gyro_interval : nullptr)) {
    T_body_camera_ = *correction * T_body_camera_;
  }
  if (out.camera_mount_event == MountStepEvent::kStepApplied) ++counters_.camera_mount_steps;
  if (out.camera_mount_event == MountStepEvent::kStepUndone) ++counters_.camera_mount_steps_undone;
  out.T_body_camera = T_body_camera_;

  const Eigen::Isometry3d step = visual.present ? visual.motion : lidar.present ? lidar.motion : predicted;
  const NodeId id = graph_.add_node(node.stamp_s, graph_.pose_of(prev) * step);
  ++counters_.nodes;
  // The lidar's scan-to-map motion over several intervals places its trajectory better than
  // the scan-to-scan motions composed since its start node.
  const Eigen::Isometry3d* lidar_from = nullptr;
  Eigen::Isometry3d lidar_map_Z;
  if (lidar.present && node.map.present && !map_spans_interval && !trajectories_[1].broken) {
    const NodeId from = graph_.node_at(node.map.from_s, config_.stamp_tolerance_s);
    const Eigen::Isometry3d* Z_from = from >= 0 ? trajectories_[1].at(from) : nullptr;
    if (Z_from) {
      lidar_map_Z = *Z_from * node.map.motion;
      lidar_from = &lidar_map_Z;
    } else {
      ++counters_.factors_outside_window;
    }
  }
  add_trajectory_pose(0, visual, prev, id, dt, nullptr);
  add_trajectory_pose(1, lidar, prev, id, dt, lidar_from);
  if (config_.gyro_factor.enabled) add_gyro_rotation(prev, id, dt, R_gyro);
  // With no sensor, or only a lidar degenerate along a direction, the motion model carries the
  // node (along that direction): without it the solver is free to wander there.
  // Before any interval is fused there is no motion model; a degenerate lidar's own motion is
  // then the best guess there is. So it is when that motion follows the lidar odometry's inertial
  // prediction along its degenerate direction: the IMU measured the change of velocity that the
  // motion model cannot know (camera disabled, nominal whole run, degenerate along the deck at
  // 66-93 s while the aircraft sped up from 1.5 to 2.5 m/s: fused 5.51 m ATE against the lidar
  // odometry's own 0.65 m).
  if (!visual.present && !(lidar.present && !lidar.degenerate)) {
    const bool lidar_guess = lidar.present && (!have_motion_model_ || lidar.degenerate_direction_inertial);
    graph_.add_between(prev, id, lidar_guess ? lidar.motion : predicted,
                       diagonal_covariance(config_.coast_sigma_translation_m, config_.coast_sigma_rotation_rad));
  }
  if (!visual.present && !lidar.present) {
    out.coasted = true;
    ++counters_.coasted_nodes;
  }
  const GraphSolveSummary s = graph_.solve();
  if (!s.converged) ++counters_.solves_not_converged;

  out.T_deck_body = graph_.pose_of(id);
  out.covariance = graph_.latest_covariance();
  last_interval_motion_ = graph_.pose_of(graph_.contains(id - 1) ? id - 1 : id).inverse() * out.T_deck_body;
  last_interval_s_ = dt;
  have_motion_model_ = true;
  visual_.discard_until(t_prev);
  latest_ = out;
  push_output(out);
}

Matrix6d FusionEstimator::pose_noise_of(int s) const {
  return white_pose_covariance(s == 0 ? config_.visual_error : config_.lidar_error);
}

void FusionEstimator::add_trajectory_pose(int s, const Candidate& c, NodeId prev, NodeId id, double dt,
                                          const Eigen::Isometry3d* Z_override) {
  Trajectory& tr = trajectories_[static_cast<std::size_t>(s)];
  if (!c.present) {
    // Left out or silent: its trajectory past this interval no longer follows the nodes'.
    if (tr.open) tr.broken = true;
    return;
  }
  if (c.degenerate) {
    // A degenerate odometry's errors pile up along directions that change from one interval to
    // the next, and leak into the others: composed into its trajectory they pulled the nodes
    // (lidar_degenerate, 4 s: the lidar had lost 2 m along the deck, and the fused pose 0.46 m).
    // Its interval motion enters alone, as a between factor without the degenerate direction,
    // and its trajectory starts again once it is whole.
    graph_.add_between(prev, id, c.motion, c.tested_covariance);
    if (tr.open) tr.broken = true;
    return;
  }
  const Matrix6d white = pose_noise_of(s);
  if (!tr.open || tr.broken || !graph_.has_sensor_pose(s, prev)) {
    // (Re)start from the fused pose: the trajectory's pose at the previous node starts there
    // (re-initialisation of the odometry from the fused pose).
    tr = Trajectory{};
    tr.open = true;
    graph_.open_trajectory(s, prev, graph_.pose_of(prev),
                           diagonal_covariance(config_.trajectory_open_sigma_translation_m,
                                               config_.trajectory_open_sigma_rotation_rad));
    graph_.add_pose(s, prev, tr.Z, white, white);
    tr.remember(prev);
  }
  tr.Z = Z_override ? *Z_override : tr.Z * c.motion;
  tr.remember(id);
  // The trajectory drifts over the interval by the motion's reported uncertainty (scaled for the
  // persistence of its errors) and the configured random walk (body frame at the node).
  graph_.add_pose(s, id, tr.Z, white,
                  walk_covariance(s == 0 ? config_.visual_error : config_.lidar_error, c.reported_covariance, dt));
}

void FusionEstimator::add_gyro_rotation(NodeId prev, NodeId id, double dt, const std::optional<Eigen::Matrix3d>& R) {
  if (!R) {
    ++counters_.gyro_intervals_uncovered;
    return;
  }
  // A between factor on the rotation alone: the gyro says nothing of the translation, which gets
  // the variance of an unobserved direction.
  Eigen::Isometry3d rotation = Eigen::Isometry3d::Identity();
  rotation.linear() = *R;
  const double horizontal = config_.gyro_factor.rate_error_horizontal_radps * dt;
  const double vertical = config_.gyro_factor.rate_error_vertical_radps * dt;
  Vector6d variance;
  variance << Eigen::Vector3d::Constant(config_.degenerate_variance), horizontal * horizontal, horizontal * horizontal,
      vertical * vertical;
  if (graph_.add_between(prev, id, rotation, variance.asDiagonal())) ++counters_.gyro_factors;
}

void FusionEstimator::push_output(const FusedPose& pose) {
  if (output_count_ == outputs_.size()) {  // the caller did not pop: the oldest goes
    output_head_ = (output_head_ + 1) % outputs_.size();
    --output_count_;
  }
  outputs_[(output_head_ + output_count_) % outputs_.size()] = pose;
  ++output_count_;
}

bool FusionEstimator::pop_fused(FusedPose& out) {
  if (output_count_ == 0) return false;
  out = outputs_[output_head_];
  output_head_ = (output_head_ + 1) % outputs_.size();
  --output_count_;
  return true;
}

std::optional<FusedPose> FusionEstimator::predicted() const {
  if (graph_.empty() || counters_.nodes == 0 || !gates_[0].admitted()) return std::nullopt;
  const std::optional<TimedMotion> ahead = visual_.since(latest_.stamp_s);
  if (!ahead) return std::nullopt;
  FusedPose p = latest_;
  p.stamp_s = ahead->to_s;
  // The camera's frames since the node, unless they turned where the gyro did not (a knocked
  // mount, a bad frame: the node after decides, but the prediction would carry it until then).
  // Then the node's last motion goes on at its velocity, turned by the gyro.
  const Matrix6d visual_covariance = ahead->covariance + 2.0 * pose_noise_of(0);
  const std::optional<GyroCheck> g =
      gyro_check(ahead->motion.linear(), visual_covariance.bottomRightCorner<3, 3>(), latest_.stamp_s, ahead->to_s);
  if (g && g->chi2 > chi_square_quantile(3, config_.disagreement_gate_z)) {
    Eigen::Isometry3d M = rescaled(last_interval_motion_, last_interval_s_, ahead->to_s - latest_.stamp_s);
    M.linear() = g->R_gyro;
    p.T_deck_body = latest_.T_deck_body * M;
    p.coasted = true;
    p.covariance = compose_covariance(latest_.covariance, M,
                                      diagonal_covariance(config_.coast_sigma_translation_m, config_.coast_sigma_rotation_rad));
    return p;
  }
  p.T_deck_body = latest_.T_deck_body * ahead->motion;
  p.covariance = compose_covariance(latest_.covariance, ahead->motion, ahead->covariance);
  return p;
}

}  // namespace deckloc::est::fusion
