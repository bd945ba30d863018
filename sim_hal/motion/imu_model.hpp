#pragma once
// A 6-axis strapdown IMU rigidly at the body origin, axes along B: specific force and angular
// rate from the analytic trajectory, plus white noise and random-walk biases. A lever arm or a
// rotated mounting would add w x (w x r) terms; the IMU is the body reference here, so none.
//
// Discrete model at period dt = 1 / rate (the usual continuous-to-discrete conversion of noise
// densities, as in Kalibr/VINS noise models):
//   measured_k = true_k + bias_k + noise_density / sqrt(dt) * n_k,
//   bias_{k+1} = bias_k + bias_random_walk * sqrt(dt) * m_k,      n_k, m_k ~ N(0, I).
#include <cstdint>
#include <functional>

#include <Eigen/Core>

#include "sim_hal/motion/kinematics.hpp"

namespace deckloc::sim::motion {

inline constexpr double kStandardGravity_mps2 = 9.80665;

// Defaults: a tactical-grade MEMS unit.
struct ImuConfig {
  double rate_hz = 100.0;                       // > 0; samples at t_k = k / rate_hz
  double accel_noise_density = 0.002;           // >= 0, m/s^2/sqrt(Hz)
  double accel_bias_random_walk = 0.0002;       // >= 0, m/s^3/sqrt(Hz)
  double gyro_noise_density = 0.0002;           // >= 0, rad/s/sqrt(Hz)
  double gyro_bias_random_walk = 2e-6;          // >= 0, rad/s^2/sqrt(Hz)
  Eigen::Vector3d initial_accel_bias_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d initial_gyro_bias_radps = Eigen::Vector3d::Zero();
  // Turn-on bias: a unit's bias differs from one power-up to the next by more than its in-run
  // walk, and no factory calibration removes it. Drawn once from the seed per axis (1 sigma,
  // >= 0) and added to the initial biases above. Tactical-grade MEMS: 2 mg, 10 degrees/hour.
  double turn_on_accel_bias_sigma_mps2 = 0.02;
  double turn_on_gyro_bias_sigma_radps = 4.8e-5;
  double gravity_mps2 = kStandardGravity_mps2;  // g_W = (0, 0, -gravity)
  std::uint64_t seed = 1;
};

struct ImuReading {
  Eigen::Vector3d specific_force_B = Eigen::Vector3d::Zero();  // m/s^2
  Eigen::Vector3d angular_rate_B = Eigen::Vector3d::Zero();    // rad/s
};

struct ImuSample {
  std::int64_t index = 0;
  double time_s = 0.0;
  ImuReading measured;
  ImuReading truth;                                           // noise- and bias-free
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();  // the bias inside `measured`
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
};

// What a perfect IMU on the body reads: f_B = R_W_B^T (a_W - g_W), w_B = body rate.
ImuReading ideal_imu_reading(const Kinematics& body_in_world, double gravity_mps2);

class ImuModel {
 public:
  // T_W_B with derivatives at a time, e.g. AircraftTrajectory::body_in_world.
  using BodyMotion = std::function<Kinematics(double t_s)>;

  // Throws std::invalid_argument for a rate that is not > 0 or a negative density.
  ImuModel(const ImuConfig& config, BodyMotion body_in_world);

  // Sample k = 0, 1, 2, ... in order. Noise for sample k comes from its own stream derived from
  // (seed, k), so the same seed gives bit-identical samples on every platform.
  ImuSample next();
  double period_s() const { return 1.0 / config_.rate_hz; }

 private:
  ImuConfig config_;
  BodyMotion body_in_world_;
  std::int64_t next_index_ = 0;
  Eigen::Vector3d accel_bias_mps2_;
  Eigen::Vector3d gyro_bias_radps_;
};

}  // namespace deckloc::sim::motion
