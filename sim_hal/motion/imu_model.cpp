#include "sim_hal/motion/imu_model.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim::motion {

namespace {

const ImuConfig& validated(const ImuConfig& c) {
  const bool ok = c.rate_hz > 0.0 && std::isfinite(c.rate_hz) && c.accel_noise_density >= 0.0 &&
                  c.accel_bias_random_walk >= 0.0 && c.gyro_noise_density >= 0.0 &&
                  c.gyro_bias_random_walk >= 0.0 && c.turn_on_accel_bias_sigma_mps2 >= 0.0 &&
                  c.turn_on_gyro_bias_sigma_radps >= 0.0 && c.initial_accel_bias_mps2.allFinite() &&
                  c.initial_gyro_bias_radps.allFinite() && std::isfinite(c.gravity_mps2);
  if (!ok) {
    std::ostringstream message;
    message << "imu model: rate must be > 0 and densities >= 0, got " << c.rate_hz << " Hz, accel "
            << c.accel_noise_density << " / " << c.accel_bias_random_walk << ", gyro "
            << c.gyro_noise_density << " / " << c.gyro_bias_random_walk << ", turn-on bias sigmas accel "
            << c.turn_on_accel_bias_sigma_mps2 << " gyro " << c.turn_on_gyro_bias_sigma_radps;
    throw std::invalid_argument(message.str());
  }
  return c;
}

Eigen::Vector3d gaussian3(SplitMix64& rng) { return {rng.gaussian(), rng.gaussian(), rng.gaussian()}; }

}  // namespace

ImuReading ideal_imu_reading(const Kinematics& body_in_world, double gravity_mps2) {
  const Eigen::Vector3d gravity_W(0.0, 0.0, -gravity_mps2);
  ImuReading reading;
  reading.specific_force_B =
      body_in_world.T_a_b.linear().transpose() * (body_in_world.acceleration_a - gravity_W);
  reading.angular_rate_B = body_in_world.angular_velocity_b;
  return reading;
}

ImuModel::ImuModel(const ImuConfig& config, BodyMotion body_in_world)
    : config_(validated(config)),
      body_in_world_(std::move(body_in_world)),
      accel_bias_mps2_(config.initial_accel_bias_mps2),
      gyro_bias_radps_(config.initial_gyro_bias_radps) {
  if (!body_in_world_) throw std::invalid_argument("imu model: no body motion given");
  // Its own stream of the seed: no sample index reaches it.
  SplitMix64 rng(derive_seed(config_.seed, std::numeric_limits<std::uint64_t>::max()));
  accel_bias_mps2_ += config_.turn_on_accel_bias_sigma_mps2 * gaussian3(rng);
  gyro_bias_radps_ += config_.turn_on_gyro_bias_sigma_radps * gaussian3(rng);
}

ImuSample ImuModel::next() {
  ImuSample sample;
  sample.index = next_index_++;
  // k / rate rather than k * period or a running sum: the nearest double to the exact multiple,
  // so converting to integer nanoseconds at the simulator's edge gives exactly k * period_ns.
  sample.time_s = static_cast<double>(sample.index) / config_.rate_hz;
  sample.truth = ideal_imu_reading(body_in_world_(sample.time_s), config_.gravity_mps2);
  sample.accel_bias_mps2 = accel_bias_mps2_;
  sample.gyro_bias_radps = gyro_bias_radps_;

  const double sqrt_rate = std::sqrt(config_.rate_hz);  // 1 / sqrt(dt)
  SplitMix64 rng(derive_seed(config_.seed, static_cast<std::uint64_t>(sample.index)));
  sample.measured.specific_force_B = sample.truth.specific_force_B + accel_bias_mps2_ +
                                     config_.accel_noise_density * sqrt_rate * gaussian3(rng);
  sample.measured.angular_rate_B = sample.truth.angular_rate_B + gyro_bias_radps_ +
                                   config_.gyro_noise_density * sqrt_rate * gaussian3(rng);
  accel_bias_mps2_ += config_.accel_bias_random_walk / sqrt_rate * gaussian3(rng);
  gyro_bias_radps_ += config_.gyro_bias_random_walk / sqrt_rate * gaussian3(rng);
  return sample;
}

}  // namespace deckloc::sim::motion
