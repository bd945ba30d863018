#include "estimation/lidar_odometry/lidar_odometry.hpp"

#include <algorithm>

#include "estimation/lidar_odometry/deskew.hpp"

namespace deckloc::est::lo {
namespace {

// The motion over dt when the lidar moves by `per_sweep` every sweep (constant velocity, eq. 16's
// initial guess); dt may span several sweeps when scans were dropped.
Eigen::Isometry3d scale_motion(const Eigen::Isometry3d& per_sweep, double dt_s, double sweep_s) {
  return sweep_s > 0 ? interpolate_motion(per_sweep, dt_s / sweep_s) : per_sweep;
}

// diag(R, R): rotates both halves of a [dt; dtheta] tangent.
Matrix6d block_rotation(const Eigen::Matrix3d& R) {
  Matrix6d A = Matrix6d::Zero();
  A.topLeftCorner<3, 3>() = R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

Matrix6d inverse_of(const Matrix6d& M) { return M.ldlt().solve(Matrix6d::Identity()); }

// [dt; dtheta] of a left perturbation in frame a, re-expressed in frame b = a rotated by R_a_b.
Matrix6d rotate_covariance(const Matrix6d& cov, const Eigen::Matrix3d& R_b_a) {
  const Matrix6d A = block_rotation(R_b_a);
  return A * cov * A.transpose();
}

}  // namespace

const char* to_string(HealthState s) {
  switch (s) {
    case HealthState::kOk: return "ok";
    case HealthState::kDegenerate: return "degenerate";
    case HealthState::kLost: return "lost";
  }
  return "?";
}

LidarOdometry::LidarOdometry(const LidarOdometryConfig& config)
    : config_(config),
      rings_(config.rings),
      extractor_(config.features, config.max_rings, config.max_points),
      scan_matcher_(config.match, config.max_rings, config.max_points),
      map_(config.map),
      map_matcher_(config.match, map_),
      registration_(config.match, config.degeneracy),
      voxel_filter_(config.max_points) {
  points_.reserve(config.max_points);
  map_source_.edges.reserve(config.max_points);
  map_source_.planes.reserve(config.max_points);
  map_source_.paint_targets.reserve(config.max_points);
  for (FeatureSet& f : features_) {
    f.edges.reserve(config.max_points / 4);
    f.planes.reserve(config.max_points / 4);
    f.edge_targets.reserve(config.max_points);
    f.plane_targets.reserve(config.max_points);
    f.paint_targets.reserve(config.max_points);
  }
}

const OdometryStep& LidarOdometry::process(const LidarSweep& sweep, const InertialSamples* imu) {
  const double duration = sweep.duration_s;
  points_.assign(sweep.points.begin(),
                 sweep.points.begin() + static_cast<long>(std::min(sweep.points.size(), config_.max_points)));
  if (std::any_of(points_.begin(), points_.end(), [](const LidarPoint& p) { return p.ring == kUnknownRing; })) {
    rings_.assign(points_);
  }
  current_ ^= 1;
  FeatureSet& cur = features_[current_];
  extractor_.extract(points_, cur);

  step_ = OdometryStep{};
  step_.stamp_s = sweep.stamp_s;
  step_.previous_stamp_s = last_stamp_s_;
  step_.edges = cur.edges.size();
  step_.planes = cur.planes.size();
  ++sweeps_;
  // The gyro's rotation within this sweep, when the IMU covers it; it needs no velocity, so even
  // the first two sweeps have it.
  InertialSweepProfile& profile = sweep_profiles_[current_];
  profile.invalidate();
  if (imu != nullptr && config_.inertial.enabled && config_.inertial.deskew) {
    step_.inertial_deskew = profile.build(*imu, sweep.stamp_s, duration, config_.inertial.T_imu_lidar,
                                          config_.inertial.max_sample_gap_s);
  }

  if (!initialised_) {
    // The first sweep defines the map frame. With no motion known yet it is taken as static (but
    // for the gyro's rotation) for the first scan-to-scan match, and enters the map only once the
    // second sweep has given the motion to deskew it with.
    deskew_sweep(cur, profile, Eigen::Isometry3d::Identity(), duration);
    scan_matcher_.set_target(cur);
    initialised_ = true;
    last_stamp_s_ = last_map_stamp_s_ = stamp_before_s_ = sweep.stamp_s;
    T_map_before_ = T_map_lidar_;
    step_.T_map_lidar = T_map_lidar_;
    return step_;
  }

  // 3-4: deskew with the predicted motion and register against the previous sweep.
  const double dt = sweep.stamp_s - last_stamp_s_;
  const double sweeps = duration > 0 ? dt / duration : 1.0;  // > 1 when scans were dropped
  // The motion prior needs a velocity: none on the second sweep, whose guess is "standing still".
  const bool velocity_known = sweeps_ > 2;
  Eigen::Isometry3d guess = scale_motion(velocity_, dt, duration);
  step_.inertial_prediction = velocity_known && imu != nullptr && config_.inertial.enabled &&
                              inertial_guess(*imu, sweep.stamp_s, duration, guess);
  // The gyro's rotation since the last sweep, which the solved motions below turn into the
  // correction of the next deskews (the ship's rotation, which the deck does not show). The
  // inertial guess's rotation is that one, over the same interval: not integrated twice.
  Eigen::Matrix3d R_gyro_interval = guess.linear();
  const bool gyro_interval =
      profile.valid() &&
      (step_.inertial_prediction || gyro_rotation(*imu, last_stamp_s_, sweep.stamp_s, R_gyro_interval));
  if (config_.deskew) {
    deskew_sweep(cur, profile, step_.inertial_prediction ? scale_motion(guess, duration, dt) : velocity_, duration);
  }
  const Matrix6d guess_covariance = predicted_motion_covariance(sweeps, duration, step_.inertial_prediction);
  const MotionPrior scan_prior{guess, inverse_of(guess_covariance)};
  step_.scan_result = registration_.solve(scan_matcher_, cur, guess, velocity_known ? &scan_prior : nullptr);
  const Eigen::Isometry3d motion = step_.scan_result.ok() ? step_.scan_result.T : guess;
  step_.has_motion = true;
  step_.scan_motion = motion;
  step_.scan_covariance = step_.scan_result.covariance;

  // 5: re-deskew with the solved motion (per sweep).
  if (config_.deskew) deskew_sweep(cur, profile, scale_motion(motion, duration, dt), duration);
  if (map_.empty()) {
    FeatureSet& first = features_[current_ ^ 1];
    if (config_.deskew) {
      deskew_sweep(first, sweep_profiles_[current_ ^ 1], scale_motion(motion, duration, dt), duration);
    }
    map_.insert(first, T_map_lidar_);
  }

  // 6: refine against the local map.
  const Eigen::Isometry3d T_previous = T_map_lidar_;
  T_map_lidar_ = T_map_lidar_ * motion;
  const bool map_turn = config_.map_every_n_scans <= 1 || sweeps_ % config_.map_every_n_scans == 0;
  if (map_turn) run_scan_to_map(T_previous, guess, velocity_known ? &guess_covariance : nullptr);

  // What the sweep taught about its motion: the scene's information from the solve that set the
  // pose (the map's, in the previous lidar frame, or the scan's), plus the prediction's.
  Matrix6d information = velocity_known ? inverse_of(guess_covariance) : Matrix6d::Zero();
  if (step_.map_refined) {
    const Matrix6d A = block_rotation(T_previous.linear());
    information += A.transpose() * registration_.measurement_information(step_.map_result) * A;
  } else if (step_.scan_result.ok()) {
    information += registration_.measurement_information(step_.scan_result);
  }
  update_velocity_covariance(information, sweeps);
  const Eigen::Isometry3d solved = T_previous.inverse() * T_map_lidar_;
  velocity_ = scale_motion(solved, duration, dt);
  if (gyro_interval && (step_.map_refined || step_.scan_result.ok())) {
    update_gyro_correction(R_gyro_interval, solved, sweeps, duration);
  }
  step_.T_map_lidar = T_map_lidar_;
  if (map_.wants_keyframe(T_map_lidar_)) map_.insert(cur, T_map_lidar_);
  scan_matcher_.set_target(cur);
  stamp_before_s_ = last_stamp_s_;
  T_map_before_ = T_previous;
  last_stamp_s_ = sweep.stamp_s;
  update_health();
  return step_;
}

void LidarOdometry::restart(RestartFrom from) {
  map_.clear();
  published_state_ = HealthState::kOk;
  well_constrained_sweeps_ = 0;
  if (from == RestartFrom::kNextSweep) {
    // The first-sweep path keeps T_map_lidar_: the new map starts where the old one ended. The
    // motion since the last sweep is unknown, and so is what the gyro's correction was learnt on.
    initialised_ = false;
    sweeps_ = 0;
    velocity_ = Eigen::Isometry3d::Identity();
    velocity_covariance_ = Matrix6d::Zero();
    gyro_correction_ = Eigen::Quaterniond::Identity();
    return;
  }
  // The sweeps go on: the velocity, its covariance and the gyro's correction describe the motion,
  // not the map, and stay, so the next sweep keeps its motion prior. Without it, on the deck's
  // plane that leaves the along-deck motion to the paint, the sweep after a reset at 0.8 s of
  // nominal came out 9 cm long and the next 6 cm (true step 4 cm; measured).
}

void LidarOdometry::deskew_sweep(FeatureSet& set, const InertialSweepProfile& profile, const Eigen::Isometry3d& motion,
                                 double duration_s) const {
  if (profile.valid()) {
    deskew(set, profile, motion, gyro_correction_, duration_s);
  } else {
    deskew(set, motion, duration_s);
  }
}

bool LidarOdometry::gyro_rotation(const InertialSamples& imu, double t0, double t1, Eigen::Matrix3d& R_lidar) const {
  const Eigen::Matrix3d R_il = config_.inertial.T_imu_lidar.linear();
  Eigen::Matrix3d R_imu;
  if (!body_rotation(imu, t0, t1, config_.inertial.max_sample_gap_s, R_imu)) return false;
  R_lidar = R_il.transpose() * R_imu * R_il;
  return true;
}

void LidarOdometry::update_gyro_correction(const Eigen::Matrix3d& R_gyro_interval, const Eigen::Isometry3d& solved,
                                           double sweeps, double duration_s) {
  // The ship turns mostly about axes in the deck's plane (roll and pitch, ~1 mrad per sweep; its
  // yaw, 0.2 mrad per sweep in the simulator's moderate sea, is below one solve's heading error),
  // so only that part of the difference is taken as the ship's; about the deck's normal it would
  // mostly feed the solves' own heading error back into the next deskews, where the heading has
  // nothing absolute to hold it. One interval's difference also carries that solve's error
  // (~2.5 mrad) while the ship's turn is ~1 mrad per sweep and changes over seconds: smoothed over
  // the configured time constant.
  const Eigen::AngleAxisd interval(R_gyro_interval.transpose() * solved.linear());
  const Eigen::Vector3d up = -(T_map_lidar_.linear().transpose() * config_.inertial.gravity_map_mps2).normalized();
  Eigen::Vector3d phi = interval.axis() * interval.angle() / std::max(sweeps, 1.0);
  phi -= phi.dot(up) * up;
  const Eigen::Quaterniond per_sweep(Eigen::AngleAxisd(phi.norm(), phi.norm() > 0 ? phi.normalized() : up));
  const double span = std::max(sweeps, 1.0) * duration_s;
  const double tau = config_.inertial.deskew_correction_time_constant_s;
  gyro_correction_ = gyro_correction_.slerp(span / (tau + span), per_sweep).normalized();
}

bool LidarOdometry::inertial_guess(const InertialSamples& imu, double stamp_s, double duration_s,
                                   Eigen::Isometry3d& guess) const {
  const InertialConfig& c = config_.inertial;
  const double t_before = stamp_before_s_, t_previous = last_stamp_s_;
  if (!(t_previous > t_before) || !(stamp_s > t_previous) || !(duration_s > 0)) return false;
  // The IMU frame I is the rigid body the samples describe; the lidar sits on it at T_imu_lidar.
  const Eigen::Matrix3d R_imu_lidar = c.T_imu_lidar.linear();
  const Eigen::Matrix3d R_map_imu = T_map_lidar_.linear() * R_imu_lidar.transpose();  // at t_previous
  // velocity_ is the last interval's motion per sweep in the lidar frame at t_before: its mean
  // velocity, which the lidar had at the interval's middle. The new interval's mean velocity is
  // the one at its own middle, the accelerometer's change between the two added.
  const Eigen::Vector3d v_before = T_map_before_.linear() * velocity_.translation() / duration_s;
  const double middle_before = 0.5 * (t_before + t_previous), middle = 0.5 * (t_previous + stamp_s);
  Eigen::Vector3d dv;
  Eigen::Matrix3d R_lidar;
  if (!velocity_change(imu, middle_before, middle, t_previous, R_map_imu, c.T_imu_lidar.translation(),
                       c.gravity_map_mps2, c.max_sample_gap_s, dv) ||
      !gyro_rotation(imu, t_previous, stamp_s, R_lidar)) {
    return false;
  }
  guess.linear() = R_lidar;
  guess.translation() = T_map_lidar_.linear().transpose() * (v_before + dv) * (stamp_s - t_previous);
  return true;
}

Matrix6d LidarOdometry::predicted_motion_covariance(double sweeps, double duration_s, bool inertial) const {
  // The motion over `sweeps` sweeps at the tracked velocity: its uncertainty scales with the span,
  // and the velocity may have changed by a random walk of the configured size per sweep. With the
  // IMU the change is measured and only its error walks: the acceleration's over one sweep as a
  // displacement, the rotation rate's as an angle.
  Vector6d change;
  if (inertial) {
    change << Eigen::Vector3d::Constant(config_.inertial.accel_error_mps2 * duration_s * duration_s),
        Eigen::Vector3d::Constant(config_.inertial.gyro_error_radps * duration_s);
  } else {
    change << Eigen::Vector3d::Constant(config_.match.motion_change_translation_m),
        Eigen::Vector3d::Constant(config_.match.motion_change_rotation_rad);
  }
  const double n = std::max(1.0, sweeps);
  return sweeps * sweeps * velocity_covariance_ + Matrix6d(n * sweeps * sweeps * change.cwiseAbs2().asDiagonal());
}

void LidarOdometry::update_velocity_covariance(const Matrix6d& motion_information, double sweeps) {
  // A direction neither the scene nor the prediction informs gets the degenerate variance.
  const Matrix6d floor = Matrix6d::Identity() / config_.degeneracy.degenerate_variance;
  const double n = std::max(1e-6, sweeps);
  velocity_covariance_ = inverse_of(motion_information + floor) / (n * n);
}

void LidarOdometry::run_scan_to_map(const Eigen::Isometry3d& T_previous, const Eigen::Isometry3d& guess,
                                    const Matrix6d* guess_covariance) {
  if (map_.empty()) return;
  const FeatureSet& cur = features_[current_];
  voxel_filter_.apply(cur.edge_targets, config_.map_source_edge_voxel_m, map_source_.edges);
  voxel_filter_.apply(cur.plane_targets, config_.map_source_voxel_m, map_source_.planes);
  voxel_filter_.apply(cur.paint_targets, config_.map_source_voxel_m, map_source_.paint_targets);
  // The prediction T_previous * guess, its covariance carried from the previous lidar frame into
  // the map frame (the solve perturbs the pose on the left in the map frame).
  MotionPrior prior;
  if (guess_covariance != nullptr) {
    const Matrix6d A = block_rotation(T_previous.linear());
    prior.T = T_previous * guess;
    prior.information = inverse_of(A * *guess_covariance * A.transpose());
  }
  step_.map_result = registration_.solve(map_matcher_, map_source_, T_map_lidar_, guess_covariance ? &prior : nullptr);
  if (!step_.map_result.ok()) return;
  T_map_lidar_ = step_.map_result.T;
  step_.map_refined = true;
  step_.map_from_stamp_s = last_map_stamp_s_;
  step_.map_motion = T_map_last_refined_.inverse() * T_map_lidar_;
  // The solve perturbs T_map_lidar on the left in the map frame; the motion's "from" frame is the
  // previous refined lidar pose.
  step_.map_covariance = rotate_covariance(step_.map_result.covariance, T_map_last_refined_.linear().transpose());
  T_map_last_refined_ = T_map_lidar_;
  last_map_stamp_s_ = step_.stamp_s;
}

void LidarOdometry::update_health() {
  // A scan-to-map solve refused for too few correspondences analysed nothing: the health then
  // describes the scan-to-scan solve, whose motion was kept.
  const bool map_ran = step_.map_refined || (step_.map_result.status != SolveStatus::kTooFewCorrespondences &&
                                             step_.map_result.lines + step_.map_result.planes > 0);
  const RegistrationResult& r = map_ran ? step_.map_result : step_.scan_result;
  Health& h = step_.health;
  h.from_map = map_ran;
  h.cause = r.status;
  h.weakest_direction = r.degeneracy.weakest_direction;
  h.weakest_eigenvalue = r.degeneracy.eigenvalues(0);
  h.axis = r.degeneracy.weakest_axis;
  const DegeneracyConfig& d = config_.degeneracy;
  if (!step_.scan_result.ok() && !step_.map_refined) {
    h.state = HealthState::kLost;
    h.cause = step_.scan_result.status;
  } else if (r.degeneracy.degenerate()) {
    h.state = HealthState::kDegenerate;
  } else {
    h.state = HealthState::kOk;
  }
  // Hysteresis on the way back to ok (lost and degenerate are published at once).
  const bool clearly_ok = h.state == HealthState::kOk && h.weakest_eigenvalue > d.recover_factor * d.min_eigenvalue;
  well_constrained_sweeps_ = clearly_ok ? well_constrained_sweeps_ + 1 : 0;
  if (h.state == HealthState::kOk && published_state_ != HealthState::kOk && well_constrained_sweeps_ < d.recover_sweeps) {
    h.state = published_state_;
  }
  published_state_ = h.state;
}

}  // namespace deckloc::est::lo
