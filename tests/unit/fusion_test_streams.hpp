#pragma once
// Odometry streams with known truth for the fusion tests: the body taxis along a weaving path on
// the deck (constant speed, a slow turn, a little roll and pitch), a camera (optical frame, 30 Hz)
// and a lidar (10 Hz) on mounts like the rig's, each reporting its motion in its own frame with
// Gaussian noise of the covariance it reports.
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/fusion/fusion_estimator.hpp"
#include "estimation/geometry/rigid_transform.hpp"

namespace deckloc::test {

namespace fu = est::fusion;

inline Eigen::Isometry3d truth_at(double t) {
  const double speed = 2.0, weave = 3.0, omega = 0.15;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(speed * t, weave * std::sin(omega * t), 0.0);
  const double heading = std::atan2(weave * omega * std::cos(omega * t), speed);
  T.linear() = est::rotation_from_rpy(0.01 * std::sin(1.3 * t), 0.008 * std::sin(0.9 * t), heading);
  return T;
}

inline Eigen::Isometry3d camera_mount() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = est::rotation_from_rpy(-M_PI / 2, 0, -M_PI / 2);  // optical: z forward, x right, y down
  X.translation() = Eigen::Vector3d(7.0, 0.0, 1.6);
  return X;
}

inline Eigen::Isometry3d lidar_mount() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(2.0, 0.0, 3.2);
  return X;
}

struct NoiseModel {
  // Per reported motion, independent: the odometry's trajectory walks off.
  double sigma_translation_m = 0.002;
  double sigma_rotation_rad = 0.0002;
  // Per pose, independent: white noise around that walking trajectory (an odometry that
  // registers against a local map errs this way; the service's error models expect both).
  double white_translation_m = 0.0;
  double white_rotation_rad = 0.0;
  fu::Matrix6d covariance() const {
    fu::Matrix6d c = fu::Matrix6d::Zero();
    c.diagonal() << Eigen::Vector3d::Constant(sigma_translation_m * sigma_translation_m),
        Eigen::Vector3d::Constant(sigma_rotation_rad * sigma_rotation_rad);
    return c;
  }
};

inline fu::Vector6d gaussian_tangent(double sigma_translation, double sigma_rotation, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  fu::Vector6d xi;
  for (int i = 0; i < 3; ++i) xi(i) = sigma_translation * n(rng);
  for (int i = 3; i < 6; ++i) xi(i) = sigma_rotation * n(rng);
  return xi;
}

// The sensor-frame motion between t0 and t1 of a sensor on `mount`, perturbed on the right.
// `white` holds the white pose error at t0 on entry and that at t1 on return: the motion is
// that between the two perturbed poses.
inline Eigen::Isometry3d noisy_sensor_motion(double t0, double t1, const Eigen::Isometry3d& mount,
                                             const NoiseModel& noise, std::mt19937& rng, fu::Vector6d& white) {
  const Eigen::Isometry3d body = truth_at(t0).inverse() * truth_at(t1);
  const Eigen::Isometry3d sensor = mount.inverse() * body * mount;
  const fu::Vector6d xi = gaussian_tangent(noise.sigma_translation_m, noise.sigma_rotation_rad, rng);
  Eigen::Isometry3d motion = sensor * fu::exp_of(xi);
  if (noise.white_translation_m > 0 || noise.white_rotation_rad > 0) {
    const fu::Vector6d next = gaussian_tangent(noise.white_translation_m, noise.white_rotation_rad, rng);
    motion = fu::exp_of(-white) * motion * fu::exp_of(next);
    white = next;
  }
  return motion;
}

// One measurement of either odometry in time order, as the service delivers them.
struct StreamEvent {
  double stamp_s = 0;
  fu::OdometryMeasurement m;
};

struct StreamOptions {
  double duration_s = 30.0;
  double camera_rate_hz = 30.0;
  double lidar_rate_hz = 10.0;
  double camera_offset_s = 0.011;  // camera frames do not fall on the lidar's stamps
  NoiseModel visual, lidar;
  unsigned seed = 7;
};

inline std::vector<StreamEvent> make_streams(const StreamOptions& o) {
  std::mt19937 rng(o.seed);
  std::vector<StreamEvent> events;
  const double cam_dt = 1.0 / o.camera_rate_hz, lidar_dt = 1.0 / o.lidar_rate_hz;
  fu::Vector6d camera_white = fu::Vector6d::Zero(), lidar_white = fu::Vector6d::Zero();
  for (double t = o.camera_offset_s + cam_dt; t <= o.duration_s; t += cam_dt) {
    StreamEvent e;
    e.stamp_s = t;
    e.m.kind = fu::MeasurementKind::kVisualFrame;
    e.m.from_s = t - cam_dt;
    e.m.to_s = t;
    e.m.motion = noisy_sensor_motion(t - cam_dt, t, camera_mount(), o.visual, rng, camera_white);
    e.m.covariance = o.visual.covariance();
    events.push_back(e);
  }
  for (double t = lidar_dt; t <= o.duration_s + 1e-9; t += lidar_dt) {
    StreamEvent e;
    e.stamp_s = t;
    e.m.kind = fu::MeasurementKind::kLidarScan;
    e.m.from_s = t - lidar_dt;
    e.m.to_s = t;
    e.m.motion = noisy_sensor_motion(t - lidar_dt, t, lidar_mount(), o.lidar, rng, lidar_white);
    e.m.covariance = o.lidar.covariance();
    events.push_back(e);
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const StreamEvent& a, const StreamEvent& b) { return a.stamp_s < b.stamp_s; });
  return events;
}

// The fusion configured for these streams' error: each motion is the truth with independent
// noise of the covariance it reports, so by default the odometries' trajectories are random
// walks (the walk factors take the reported covariances) with no white noise of their own
// around them; the service's defaults describe the simulator's odometries, which have a lot of
// it. A little pose noise is kept so that the factors are not stiffer than the streams' noise
// (and the configured drift is next to none).
inline fu::FusionConfig stream_fusion_config() {
  fu::FusionConfig c;
  for (fu::OdometryErrorConfig* e : {&c.visual_error, &c.lidar_error}) {
    e->pose_sigma_translation_m = 0.001;
    e->pose_sigma_rotation_rad = 0.0001;
    e->drift_translation_m_per_sqrt_s = 1e-4;
    e->drift_rotation_rad_per_sqrt_s = 1e-5;
    e->reported_walk_scale = 1.0;  // the streams' interval errors are independent
  }
  return c;
}

// A fusion estimator on the test rig, starting at `start` (the truth by default).
inline fu::FusionEstimator make_estimator(const fu::FusionConfig& config = stream_fusion_config(),
                                          const Eigen::Isometry3d& start = truth_at(0.0)) {
  fu::FusionEstimator f(config, start, true, true);
  f.set_extrinsics(camera_mount(), lidar_mount());
  return f;
}

// Dead reckoning of one odometry's motions alone from the truth at its first stamp, in the body
// frame, sampled at its own stamps.
struct DeadReckoning {
  std::vector<double> stamps;
  std::vector<Eigen::Isometry3d> poses;
};

inline DeadReckoning dead_reckon(const std::vector<StreamEvent>& events, fu::MeasurementKind kind,
                                 const Eigen::Isometry3d& mount) {
  DeadReckoning d;
  bool started = false;
  Eigen::Isometry3d T;
  for (const StreamEvent& e : events) {
    if (e.m.kind != kind) continue;
    if (!started) {
      T = truth_at(e.m.from_s);
      started = true;
    }
    T = T * mount * e.m.motion * mount.inverse();
    d.stamps.push_back(e.m.to_s);
    d.poses.push_back(T);
  }
  return d;
}

inline double position_rmse(const std::vector<double>& stamps, const std::vector<Eigen::Isometry3d>& poses) {
  double sum = 0;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    sum += (poses[i].translation() - truth_at(stamps[i]).translation()).squaredNorm();
  }
  return stamps.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(stamps.size()));
}

// Feeds every event and collects the fused poses.
inline std::vector<fu::FusedPose> run_fusion(fu::FusionEstimator& f, const std::vector<StreamEvent>& events) {
  std::vector<fu::FusedPose> out;
  for (const StreamEvent& e : events) {
    f.add(e.m);
    fu::FusedPose p;
    while (f.pop_fused(p)) out.push_back(p);
  }
  return out;
}

// Gyro samples of the truth in the body frame at `rate_hz`, plus `bias`: without it, their
// zero-order hold integrates to the truth at every sample time (each holds the rate that turns
// the body from its stamp to the next one's). They run a second past `duration_s`.
inline std::vector<fu::GyroSample> gyro_of_truth(double duration_s, double rate_hz = 100.0,
                                                 const Eigen::Vector3d& bias = Eigen::Vector3d::Zero()) {
  std::vector<fu::GyroSample> out;
  const double dt = 1.0 / rate_hz;
  for (int k = 0; k * dt <= duration_s + 1.0; ++k) {
    const double t = k * dt;
    const Eigen::AngleAxisd step(truth_at(t).linear().transpose() * truth_at(t + dt).linear());
    out.push_back({t, step.axis() * step.angle() / dt + bias});
  }
  return out;
}

// run_fusion, with the gyro's samples up to each measurement's stamp fed before it, as the
// service does.
inline std::vector<fu::FusedPose> run_fusion_with_gyro(fu::FusionEstimator& f, const std::vector<StreamEvent>& events,
                                                       const std::vector<fu::GyroSample>& gyro) {
  std::size_t g = 0;
  std::vector<fu::FusedPose> out;
  for (const StreamEvent& e : events) {
    while (g < gyro.size() && gyro[g].t_s <= e.stamp_s) f.add_gyro(gyro[g++]);
    f.add(e.m);
    fu::FusedPose p;
    while (f.pop_fused(p)) out.push_back(p);
  }
  return out;
}

inline double fused_max_error(const std::vector<fu::FusedPose>& poses) {
  double worst = 0;
  for (const fu::FusedPose& p : poses) {
    worst = std::max(worst, (p.T_deck_body.translation() - truth_at(p.stamp_s).translation()).norm());
  }
  return worst;
}

inline double fused_rmse(const std::vector<fu::FusedPose>& poses) {
  std::vector<double> stamps;
  std::vector<Eigen::Isometry3d> T;
  for (const fu::FusedPose& p : poses) {
    stamps.push_back(p.stamp_s);
    T.push_back(p.T_deck_body);
  }
  return position_rmse(stamps, T);
}

}  // namespace deckloc::test
