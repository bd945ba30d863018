#pragma once
// The IMU's part in the lidar odometry's prediction (beyond the paper, whose eq. 16 starts from
// constant velocity). Between two sweeps the gyro gives the lidar's rotation and the accelerometer
// the change of its velocity, so the initial guess, the deskew and the motion prior follow a
// taxiing aircraft that speeds up, brakes or enters a turn. A direction the scene leaves
// unconstrained (along the deck with only lines along it in view) then keeps a measured velocity
// instead of the constant-velocity model's, which a weak pull of the scene walks away.
//
// The IMU measures against inertial space, the odometry against the deck. The difference enters
// as the prediction's noise (InertialConfig::accel_error_mps2 and gyro_error_radps): gravity is
// taken along the map frame's vertical at the start, so the ship's pitch and roll leak
// g * sin(angle) into the horizontal (0.1 m/s^2 at the moderate sea's 0.6 degrees of pitch,
// oscillating with its ~8 s period, so the velocity error stays bounded), and the ship's own
// rotation adds to the gyro's rate (~0.5 degrees/s at that pitch).
//
// Samples are held piecewise constant: sample i applies over [t_i, t_i+1).
#include <vector>

#include <Eigen/Geometry>

namespace deckloc::est::lo {

inline constexpr double kStandardGravityMps2 = 9.80665;

// One IMU sample in the IMU's frame I (its axes; the specific force of its origin).
struct InertialSample {
  double t_s = 0;
  Eigen::Vector3d specific_force_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_rate_radps = Eigen::Vector3d::Zero();
};

// The caller's window of samples in time order.
using InertialSamples = std::vector<InertialSample>;

struct InertialConfig {
  bool enabled = false;
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();  // the lidar's mount in the IMU frame
  // Gravity in the map frame (the first sweep's lidar frame): the deck's down, as the lidar's
  // mount and the start pose put it.
  Eigen::Vector3d gravity_map_mps2 = Eigen::Vector3d(0, 0, -kStandardGravityMps2);
  // 1 sigma of the acceleration the prediction gets wrong: the ship's tilt leaking gravity
  // (0.1 m/s^2 at 0.6 degrees), the attitude's own error, the accelerometer's bias and noise.
  double accel_error_mps2 = 0.2;
  // 1 sigma of the rotation rate it gets wrong: mostly the ship's pitch and roll rates.
  double gyro_error_radps = 0.01;
  // The samples cover an interval when none of its parts is farther than this from a sample
  // (5 periods of a 100 Hz IMU); otherwise the prediction falls back to constant velocity.
  double max_sample_gap_s = 0.05;
  // Deskew each sweep the samples cover with the gyro's rotation within it
  // (inertial_deskew.hpp) instead of at constant velocity.
  bool deskew = true;
  // The deskew's correction for the ship's turn (the gyro's rotation against the solved one) is
  // smoothed over this time constant; 0 takes each interval's as it is.
  double deskew_correction_time_constant_s = 0.5;
};

// The body B below is the rigid body the samples describe, in the IMU's axes (B = I).
// Rotation of the body over [t0, t1]: R_B(t0)^T R_B(t1). False when the samples do not cover it.
bool body_rotation(const InertialSamples& samples, double t0, double t1, double max_gap_s, Eigen::Matrix3d& R_t0_t1);

// Change over [t0, t1] of the velocity, in the map frame, of a point fixed on the body at
// `lever_B` (the lidar's origin), given the body's attitude R_map_body at t_ref in [t0, t1]:
//   dv = integral of (R_map_body(t) f_B(t) + g_map) dt + R(t1) (w(t1) x r) - R(t0) (w(t0) x r).
// False when the samples do not cover [t0, t1].
bool velocity_change(const InertialSamples& samples, double t0, double t1, double t_ref,
                     const Eigen::Matrix3d& R_map_body_ref, const Eigen::Vector3d& lever_B,
                     const Eigen::Vector3d& gravity_map, double max_gap_s, Eigen::Vector3d& dv_map);

}  // namespace deckloc::est::lo
