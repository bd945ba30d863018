#pragma once
// LOAM lidar odometry (paper §3.2) as one object fed sweep by sweep:
//   1. rings recovered from elevation when the sweep has none;
//   2. edge and planar features per ring by smoothness (eq. 13);
//   3. deskew with the predicted motion: constant velocity, or the IMU's rotation and velocity
//      change when samples come with the sweep (inertial_prediction.hpp), the rotation within
//      the sweep then the gyro's (inertial_deskew.hpp);
//   4. scan-to-scan registration (eqs. 14-16) against the previous sweep, from that guess;
//   5. re-deskew with the solved motion (its translation; the gyro's rotation where it has one);
//   6. scan-to-map registration against the bounded local map, from the scan-to-scan result;
//   7. the map takes the sweep as a keyframe when the lidar has moved enough.
// Each registration reports its normal matrix's eigenvalues and weakest direction; degenerate
// directions keep their prediction (solution remapping) and the health says which axis.
// No threads, files or clocks: the caller supplies the sweeps and their times.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "estimation/lidar_odometry/feature_extraction.hpp"
#include "estimation/lidar_odometry/inertial_deskew.hpp"
#include "estimation/lidar_odometry/lidar_odometry_config.hpp"
#include "estimation/lidar_odometry/lidar_point.hpp"
#include "estimation/lidar_odometry/local_map.hpp"
#include "estimation/lidar_odometry/map_matcher.hpp"
#include "estimation/lidar_odometry/registration.hpp"
#include "estimation/lidar_odometry/ring_recovery.hpp"
#include "estimation/lidar_odometry/scan_matcher.hpp"
#include "estimation/lidar_odometry/voxel_filter.hpp"

namespace deckloc::est::lo {

enum class HealthState { kOk, kDegenerate, kLost };
const char* to_string(HealthState s);

struct Health {
  HealthState state = HealthState::kOk;
  // kDegenerate: the weakest direction of the last registration ([t; theta] in its target frame,
  // the map frame for scan-to-map) and its dominant axis. kLost: why.
  Axis axis = Axis::kX;
  Vector6d weakest_direction = Vector6d::Zero();
  double weakest_eigenvalue = 0;
  SolveStatus cause = SolveStatus::kOk;
  bool from_map = false;  // which registration the health describes
};

struct OdometryStep {
  double stamp_s = 0, previous_stamp_s = 0;
  bool has_motion = false;  // false on the first sweep
  bool inertial_prediction = false;  // the guess and its prior came from the IMU (else constant velocity)
  bool inertial_deskew = false;      // deskewed with the gyro's rotation within the sweep
  // Scan-to-scan: T_{L(k-1) L(k)} (sweep-start frames) and its covariance in [dt; dtheta] of the
  // L(k-1) frame.
  Eigen::Isometry3d scan_motion = Eigen::Isometry3d::Identity();
  Matrix6d scan_covariance = Matrix6d::Identity();
  RegistrationResult scan_result;
  // Scan-to-map: the refined pose and the motion since the previous scan-to-map pose.
  bool map_refined = false;
  double map_from_stamp_s = 0;
  Eigen::Isometry3d map_motion = Eigen::Isometry3d::Identity();
  Matrix6d map_covariance = Matrix6d::Identity();
  RegistrationResult map_result;
  Eigen::Isometry3d T_map_lidar = Eigen::Isometry3d::Identity();  // map = the first sweep's frame
  Health health;
  std::size_t edges = 0, planes = 0;  // |E_k|, |H_k|
};

// What the first sweep after a restart is registered against.
enum class RestartFrom : std::uint8_t {
  kLastSweep,  // the sweep before the restart: the restart happens between two consecutive sweeps
  kNextSweep,  // nothing: the sweeps before were not kept up with (a pause), so the last one is
               // stale and the motion since is unknown; the next sweep starts as a run's first
};

class LidarOdometry {
 public:
  explicit LidarOdometry(const LidarOdometryConfig& config);

  // Processes one sweep; the points may be reordered or have their rings assigned. With
  // config.inertial enabled, `imu` holds the samples from at least half a sweep before the
  // previous sweep's start up to this sweep's start (older and later ones are ignored).
  const OdometryStep& process(const LidarSweep& sweep, const InertialSamples* imu = nullptr);
  // Starts again at the latest pose (a commanded reset): the local map and the health history are
  // dropped. The next sweep is registered against the last one with the tracked velocity and its
  // covariance as the motion prior, and starts a new map with it; the map frame and the pose stay,
  // so T_map_lidar goes on without a jump and no sweep's motion is lost. With RestartFrom::kNextSweep
  // (after a pause) the next sweep is not registered: it starts the new map at the latest pose,
  // with no motion, as a run's first does.
  void restart(RestartFrom from = RestartFrom::kLastSweep);
  const LocalMap& map() const { return map_; }
  const FeatureSet& last_features() const { return features_[current_]; }
  const LidarOdometryConfig& config() const { return config_; }

 private:
  void run_scan_to_map(const Eigen::Isometry3d& T_previous, const Eigen::Isometry3d& guess,
                       const Matrix6d* guess_covariance);
  bool inertial_guess(const InertialSamples& imu, double stamp_s, double duration_s, Eigen::Isometry3d& guess) const;
  // The gyro's rotation over [t0, t1] in the lidar's axes; false when the samples do not cover it.
  bool gyro_rotation(const InertialSamples& imu, double t0, double t1, Eigen::Matrix3d& R_lidar) const;
  // gyro_correction_ from an interval of `sweeps` sweeps: the gyro's rotation and the solved one.
  void update_gyro_correction(const Eigen::Matrix3d& R_gyro_interval, const Eigen::Isometry3d& solved, double sweeps,
                              double duration_s);
  // Deskews `set` with `motion` over one sweep: through `profile` (its sweep's) when it is valid.
  void deskew_sweep(FeatureSet& set, const InertialSweepProfile& profile, const Eigen::Isometry3d& motion,
                    double duration_s) const;
  Matrix6d predicted_motion_covariance(double sweeps, double duration_s, bool inertial) const;
  void update_velocity_covariance(const Matrix6d& motion_information, double sweeps);
  void update_health();

  LidarOdometryConfig config_;
  RingRecovery rings_;
  FeatureExtractor extractor_;
  ScanMatcher scan_matcher_;
  LocalMap map_;
  MapMatcher map_matcher_;
  Registration registration_;
  std::vector<LidarPoint> points_;
  std::array<FeatureSet, 2> features_;  // current and previous sweep, swapped each sweep
  FeatureSet map_source_;               // the current sweep's candidates, thinned, for scan-to-map
  VoxelFilter voxel_filter_;
  // The gyro's rotation within the current and the previous sweep (indexed as features_).
  std::array<InertialSweepProfile, 2> sweep_profiles_;
  // The rotation over one sweep that takes the gyro's to the deck-relative one (the ship's turn,
  // inertial_deskew.hpp), from the solved intervals, smoothed.
  Eigen::Quaterniond gyro_correction_ = Eigen::Quaterniond::Identity();
  std::size_t current_ = 0;
  bool initialised_ = false;
  long sweeps_ = 0;
  double last_stamp_s_ = 0, last_map_stamp_s_ = 0;
  double stamp_before_s_ = 0;  // the sweep before the last one: velocity_ runs from it
  Eigen::Isometry3d T_map_before_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d velocity_ = Eigen::Isometry3d::Identity();  // motion over one sweep
  // Covariance of velocity_ in its tangent [dt; dtheta] (lidar frame at the sweep start).
  Matrix6d velocity_covariance_ = Matrix6d::Zero();
  Eigen::Isometry3d T_map_lidar_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_map_last_refined_ = Eigen::Isometry3d::Identity();
  OdometryStep step_;
  HealthState published_state_ = HealthState::kOk;  // with hysteresis (DegeneracyConfig)
  int well_constrained_sweeps_ = 0;
};

}  // namespace deckloc::est::lo
