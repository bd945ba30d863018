// The lidar odometry task (declared in processing_tasks.hpp): scans from the lidar queue through
// est::lo::LidarOdometry; relative motions with covariance and health (degenerate direction) to
// fusion, T_deck_body to lo.tum, health changes to health.csv.
#include "firmware_app/service/processing_tasks.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

#include "estimation/lidar_odometry/lidar_odometry.hpp"
#include "firmware_app/config/transform_config.hpp"
#include "firmware_app/service/task_loop.hpp"
#include "sim_hal/replay/pose_conversions.hpp"

namespace deckloc::app {
namespace {

// The IMU samples may miss this many periods in a row (a late or dropped sample) before the
// prediction of a scan falls back to constant velocity.
constexpr double kImuMaxMissedSamples = 5.0;
// The IMU samples kept for the next scan: those of this many sweeps (the prediction reaches back
// half a sweep before the previous scan).
constexpr double kImuWindowSweeps = 4.0;

void copy_covariance(const est::lo::Matrix6d& cov, std::array<double, 36>& out) {
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) out[static_cast<std::size_t>(r * 6 + c)] = cov(r, c);
  }
}

// Runs the lidar odometry on the scans of the lidar queue and publishes its results: relative
// motions with covariance to fusion, T_deck_body to lo.tum, and health changes to health.csv.
class LidarOdometryRunner {
 public:
  explicit LidarOdometryRunner(Pipeline& p)
      : p_(p),
        odometry_(lidar_odometry_config_of(p.config, p.rig)),
        T_body_lidar_(body_lidar_of(p.config, p.rig)),
        T_deck_map_(sim::isometry_from_pose(to_pose(p.config.lidar_odometry.initial_pose)) * T_body_lidar_),
        resets_(p.odometry_resets),
        pause_(p.mode),
        imu_capacity_(static_cast<std::size_t>(
            std::ceil(kImuWindowSweeps * p.config.sensors.imu.rate_hz / p.config.sensors.lidar.rate_hz))) {
    sweep_.points.reserve(static_cast<std::size_t>(p.config.sensors.lidar.max_points));
    imu_.reserve(imu_capacity_);
  }

  // An IMU sample for the prediction of the next scans: the window keeps the latest ones.
  void take_imu(const hal::ImuSample& s) {
    if (!odometry_.config().inertial.enabled) return;
    if (imu_.size() >= imu_capacity_) imu_.erase(imu_.begin());
    imu_.push_back(inertial_sample_of(s));
  }

  void process(const hal::LidarScan& scan) {
    // After a pause the first scan starts a new map at the latest pose, registered against
    // nothing (the last scan before the pause is stale): lo.tum has no row across the pause and
    // fusion no motion.
    const auto resume = [this] {
      odometry_.restart(est::lo::RestartFrom::kNextSweep);
      reported_ = false;
    };
    if (!follow_mode_for_odometry(p_, pause_, resets_, EstimatorId::kLidarOdometry, scan.stamp, "scan", resume)) {
      return;
    }
    if (resets_.take()) restart(scan.stamp);
    sweep_.stamp_s = to_seconds(scan.stamp);
    sweep_.duration_s = scan.sweep_duration > 0 ? to_seconds(scan.sweep_duration) : 1.0 / p_.config.sensors.lidar.rate_hz;
    sweep_.points.clear();
    for (const hal::LidarPoint& hp : scan) {
      est::lo::LidarPoint q;
      q.x = hp.x;
      q.y = hp.y;
      q.z = hp.z;
      q.intensity = hp.intensity;
      q.time_offset_s = hp.time_offset_s;
      q.ring = hp.ring == hal::kRingUnknown ? est::lo::kUnknownRing : hp.ring;
      sweep_.points.push_back(q);
    }
    const est::lo::OdometryStep& step = odometry_.process(sweep_, &imu_);
    // Fusion gets only motions a registration produced; a failed one (lost) is not a measurement.
    // The scan-to-map motion first: fusion may solve the sweep's node as soon as one arrives, and
    // the refined motion is the one it prefers.
    if (step.map_refined) {
      stage_motion(OdometryMessage::Source::kLidarMap, step.map_from_stamp_s, step.map_motion, step.map_covariance);
    }
    if (step.has_motion && step.scan_result.ok()) {
      stage_motion(OdometryMessage::Source::kLidarScan, step.previous_stamp_s, step.scan_motion, step.scan_covariance);
    }
    stage_health(step);
    TrajectorySample pose;
    pose.stream = TrajectoryStream::kLidar;
    pose.pose.stamp = scan.stamp;
    pose.pose.pose = sim::pose_from_isometry(T_deck_map_ * step.T_map_lidar * T_body_lidar_.inverse());
    p_.send_output(pose);
    publish_health(scan.stamp, step);
  }

  // DL_Reset of the odometries: the map goes and this scan starts a new one, registered against
  // the last scan, so lo.tum and the motions to fusion go on without a gap.
  void restart(TimeNs stamp) {
    odometry_.restart();
    send_estimator_health(p_, stamp, EstimatorId::kLidarOdometry, last_state_,
                          "restarting: a new map from this scan at the latest pose (CAN reset)");
    reported_ = false;  // the next scan's health is reported whatever it is
  }

  // Hands the staged motions to fusion: called after the activation has been timed (see
  // run_queue_task), so the order of the output records does not depend on thread timing.
  void publish_staged() {
    for (std::size_t i = 0; i < staged_count_; ++i) {
      p_.send(p_.odometry_queue, staged_[i], TaskId::kFusion);
      // Calibration chains the scan-to-map motions (each from the previous map-refined sweep) into
      // the lidar's path. The scan-to-scan ones stray where the map holds (at 26.5 s of full-size
      // nominal they turned 1.1 degrees in half a second, the truth 0.2); chained, they left the
      // hand-eye 0.36 / 0.26 / 0.12 degrees off about camera x / y / z on CI-size nominal, the
      // map-refined ones 0.08 / 0.02 / 0.01.
      if (staged_[i].source == OdometryMessage::Source::kLidarMap)
        p_.send_to_calibration(staged_[i]);
    }
    staged_count_ = 0;
  }

 private:
  void stage_motion(OdometryMessage::Source source, double from_s, const Eigen::Isometry3d& motion,
                    const est::lo::Matrix6d& covariance) {
    OdometryMessage& m = staged_[staged_count_++];
    m = OdometryMessage{};
    m.source = source;
    m.from_stamp = from_seconds(from_s);
    m.to_stamp = from_seconds(sweep_.stamp_s);
    m.motion = sim::pose_from_isometry(motion);
    copy_covariance(covariance, m.covariance);
  }

  // Fusion takes the health with each motion: which state, and the degenerate direction in the
  // current lidar frame (the registration reports it in its target frame: the previous sweep's,
  // about the current one's for scan-to-scan, or the map's).
  void stage_health(const est::lo::OdometryStep& step) {
    const est::lo::Health& h = step.health;
    const EstimatorState state = h.state == est::lo::HealthState::kOk           ? EstimatorState::kOk
                                 : h.state == est::lo::HealthState::kDegenerate ? EstimatorState::kDegenerate
                                                                                : EstimatorState::kLost;
    const Eigen::Matrix3d R_lidar_target =
        h.from_map ? Eigen::Matrix3d(step.T_map_lidar.linear().transpose()) : Eigen::Matrix3d::Identity();
    est::lo::Vector6d d;
    d << R_lidar_target * h.weakest_direction.head<3>(), R_lidar_target * h.weakest_direction.tail<3>();
    for (std::size_t i = 0; i < staged_count_; ++i) {
      staged_[i].health = state;
      for (int k = 0; k < 6; ++k) staged_[i].degenerate_direction[static_cast<std::size_t>(k)] = d(k);
      // The registration keeps the prediction along a degenerate direction (solution remapping).
      staged_[i].degenerate_direction_inertial = step.inertial_prediction;
    }
  }

  // The weakest direction in deck axes: x / y / z for a translation, roll / pitch / yaw for a
  // rotation (whichever part dominates the unit eigenvector).
  static const char* deck_axis_of(const est::lo::Health& h, const Eigen::Matrix3d& R_deck_target) {
    const Eigen::Vector3d t = R_deck_target * h.weakest_direction.head<3>();
    const Eigen::Vector3d r = R_deck_target * h.weakest_direction.tail<3>();
    static const char* const kTranslation[] = {"x", "y", "z"};
    static const char* const kRotation[] = {"roll", "pitch", "yaw"};
    Eigen::Index i = 0;
    if (t.norm() >= r.norm()) {
      t.cwiseAbs().maxCoeff(&i);
      return kTranslation[i];
    }
    r.cwiseAbs().maxCoeff(&i);
    return kRotation[i];
  }

  void publish_health(TimeNs stamp, const est::lo::OdometryStep& step) {
    const est::lo::Health& h = step.health;
    const EstimatorState state = h.state == est::lo::HealthState::kOk           ? EstimatorState::kOk
                                 : h.state == est::lo::HealthState::kDegenerate ? EstimatorState::kDegenerate
                                                                                : EstimatorState::kLost;
    const Eigen::Matrix3d R_deck_target = h.from_map ? Eigen::Matrix3d(T_deck_map_.linear())
                                                     : Eigen::Matrix3d((T_deck_map_ * step.T_map_lidar).linear());
    const char* axis = state == EstimatorState::kDegenerate ? deck_axis_of(h, R_deck_target) : "";
    if (reported_ && state == last_state_ && axis == last_axis_) return;
    reported_ = true;
    last_state_ = state;
    last_axis_ = axis;
    const est::lo::RegistrationResult& r = h.from_map ? step.map_result : step.scan_result;
    char text[150];  // shorter than the reason field, which always ends in a terminator
    switch (state) {
      case EstimatorState::kOk:
        if (step.has_motion) {
          std::snprintf(text, sizeof text, "tracking: weakest eigenvalue %.1f (%zu lines, %zu planes)",
                        h.weakest_eigenvalue, r.lines, r.planes);
        } else {
          std::snprintf(text, sizeof text, "first sweep: the map starts here (%zu edges, %zu planar features)",
                        step.edges, step.planes);
        }
        break;
      case EstimatorState::kWeak:  // not a lidar odometry state (it says degenerate, along an axis)
      case EstimatorState::kDegenerate:
        std::snprintf(text, sizeof text,
                      "degenerate along deck %s: weakest eigenvalue %.2f < %.2f (%s, %zu lines, %zu planes)", axis,
                      h.weakest_eigenvalue, p_.config.lidar_odometry.degenerate_eigenvalue,
                      h.from_map ? "scan-to-map" : "scan-to-scan", r.lines, r.planes);
        break;
      case EstimatorState::kPaused:  // not the odometry's own state: follow_mode_for_odometry reports it
      case EstimatorState::kLost:
        std::snprintf(text, sizeof text, "lost: %s (%zu lines, %zu planes, %zu edges, %zu planar features)",
                      est::lo::to_string(h.cause), r.lines, r.planes, step.edges, step.planes);
        break;
    }
    send_estimator_health(p_, stamp, EstimatorId::kLidarOdometry, state, text);
  }

  Pipeline& p_;
  est::lo::LidarOdometry odometry_;
  Eigen::Isometry3d T_body_lidar_;
  Eigen::Isometry3d T_deck_map_;  // the map is the first scan's lidar frame
  ResetWatch resets_;
  PauseWatch pause_;
  est::lo::LidarSweep sweep_;
  std::size_t imu_capacity_;
  est::lo::InertialSamples imu_;  // the latest samples, in time order, at most imu_capacity_
  std::array<OdometryMessage, 2> staged_{};  // at most one scan-to-scan and one scan-to-map motion
  std::size_t staged_count_ = 0;
  bool reported_ = false;
  EstimatorState last_state_ = EstimatorState::kOk;
  const char* last_axis_ = "";
};

}  // namespace

Eigen::Isometry3d body_lidar_of(const ServiceConfig& cfg, const hal::RigDescription& rig) {
  if (rig.T_camera_lidar) {
    return sim::isometry_from_pose(to_pose(cfg.sensors.camera.T_body_camera)) *
           sim::isometry_from_pose(*rig.T_camera_lidar);
  }
  return sim::isometry_from_pose(to_pose(cfg.sensors.lidar.T_body_lidar));
}

est::lo::LidarOdometryConfig lidar_odometry_config_of(const ServiceConfig& cfg, const hal::RigDescription& rig) {
  const LidarOdometryTaskConfig& t = cfg.lidar_odometry;
  est::lo::LidarOdometryConfig c;
  c.rings.beams = rig.lidar ? rig.lidar->beams : cfg.sensors.lidar.beams;
  c.max_points = static_cast<std::size_t>(cfg.sensors.lidar.max_points);
  c.deskew = t.deskew;
  c.map_every_n_scans = t.map_every_n_scans;
  c.features.edge_threshold = t.edge_threshold;
  c.features.planar_threshold = t.planar_threshold;
  c.features.edges_per_sector = t.edges_per_sector;
  c.features.planes_per_sector = t.planes_per_sector;
  c.features.min_range_m = std::max(t.min_range_m, cfg.sensors.lidar.min_range_m);
  c.features.max_range_m = std::min(t.max_range_m, cfg.sensors.lidar.max_range_m);
  c.match.huber_loss_m = t.huber_loss_m;
  c.match.edge_weight = t.edge_weight;
  c.features.paint_contrast = t.paint_contrast;
  c.match.paint_weight = t.paint_weight;
  c.match.max_iterations = t.max_iterations;
  c.degeneracy.min_eigenvalue = t.degenerate_eigenvalue;
  c.degeneracy.unobserved_eigenvalue = t.unobserved_eigenvalue;
  c.map.keyframes = static_cast<std::size_t>(t.map_keyframes);
  c.map.max_points_per_keyframe = static_cast<std::size_t>(t.map_points_per_keyframe);
  c.map.voxel_size_m = t.map_voxel_m;
  c.map.keyframe_distance_m = t.keyframe_distance_m;
  c.map.keyframe_angle_deg = t.keyframe_angle_deg;
  c.inertial.enabled = imu_aids_lidar_odometry(cfg);
  c.inertial.accel_error_mps2 = t.imu_accel_error_mps2;
  c.inertial.gyro_error_radps = t.imu_gyro_error_radps;
  c.inertial.deskew = t.imu_deskew;
  c.inertial.deskew_correction_time_constant_s = t.imu_deskew_correction_s;
  c.inertial.max_sample_gap_s = kImuMaxMissedSamples / cfg.sensors.imu.rate_hz;
  const Eigen::Isometry3d T_body_lidar = body_lidar_of(cfg, rig);
  c.inertial.T_imu_lidar = sim::isometry_from_pose(to_pose(cfg.sensors.imu.T_body_imu)).inverse() * T_body_lidar;
  // The map is the first scan's lidar frame; the deck's down in it, as the start pose puts it.
  const Eigen::Isometry3d T_deck_map = sim::isometry_from_pose(to_pose(t.initial_pose)) * T_body_lidar;
  c.inertial.gravity_map_mps2 = T_deck_map.linear().transpose() * Eigen::Vector3d(0, 0, -est::lo::kStandardGravityMps2);
  return c;
}

bool imu_aids_lidar_odometry(const ServiceConfig& cfg) {
  const LidarOdometryTaskConfig& t = cfg.lidar_odometry;
  return t.enabled && t.imu_aided && cfg.sensors.imu.enabled && cfg.sensors.lidar.enabled;
}

est::lo::InertialSample inertial_sample_of(const hal::ImuSample& s) {
  est::lo::InertialSample x;
  x.t_s = to_seconds(s.stamp);
  x.specific_force_mps2 = Eigen::Vector3d(s.specific_force[0], s.specific_force[1], s.specific_force[2]);
  x.angular_rate_radps = Eigen::Vector3d(s.angular_rate[0], s.angular_rate[1], s.angular_rate[2]);
  return x;
}

void run_lidar_odometry_task(Pipeline& p) {
  // Allocated once, before the first scan: the odometry's buffers and its bounded local map.
  std::unique_ptr<LidarOdometryRunner> runner;
  if (p.config.lidar_odometry.enabled) runner = std::make_unique<LidarOdometryRunner>(p);
  run_queue_task(
      p, TaskId::kLidarOdometry,
      [&p, &runner]() -> std::optional<Handled> {
        // IMU samples first: every one sent before a scan is then taken before that scan.
        hal::ImuSample imu;
        if (p.imu_queue.pop(imu)) {
          if (runner) runner->take_imu(imu);
          return Handled{imu.stamp, false};
        }
        LidarMessage msg;
        if (!p.lidar_queue.pop(msg)) return std::nullopt;
        if (runner) runner->process(*msg.scan);
        return Handled{msg.scan->stamp, true};  // the slot returns to the pool when msg goes out of scope
      },
      [&runner] {
        if (runner) runner->publish_staged();
      });
}

}  // namespace deckloc::app
