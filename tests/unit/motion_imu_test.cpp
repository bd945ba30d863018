#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sim_hal/motion/aircraft_trajectory.hpp"
#include "sim_hal/motion/imu_model.hpp"

namespace deckloc::sim::motion {
namespace {

ImuModel::BodyMotion at_rest_on_level_deck() {
  return [](double) { return stationary(Eigen::Isometry3d::Identity()); };
}

ImuConfig noiseless() {
  ImuConfig config;
  config.accel_noise_density = config.accel_bias_random_walk = 0.0;
  config.gyro_noise_density = config.gyro_bias_random_walk = 0.0;
  config.turn_on_accel_bias_sigma_mps2 = config.turn_on_gyro_bias_sigma_radps = 0.0;
  return config;
}

std::vector<ImuSample> run(ImuModel& imu, int count) {
  std::vector<ImuSample> samples;
  for (int i = 0; i < count; ++i) samples.push_back(imu.next());
  return samples;
}

TEST(MotionImu, AtRestReadsGravityUpAndGyroBias) {
  ImuConfig config;
  config.turn_on_accel_bias_sigma_mps2 = config.turn_on_gyro_bias_sigma_radps = 0.0;  // the bias is the one given
  config.initial_gyro_bias_radps = {0.001, -0.002, 0.0005};
  ImuModel imu(config, at_rest_on_level_deck());
  constexpr int kSamples = 2000;
  Eigen::Vector3d mean_force = Eigen::Vector3d::Zero(), mean_rate = Eigen::Vector3d::Zero();
  for (const ImuSample& s : run(imu, kSamples)) {
    mean_force += s.measured.specific_force_B / kSamples;
    mean_rate += s.measured.angular_rate_B / kSamples;
  }
  // Five standard deviations of the window mean, per axis: white noise contributes
  // density^2 * rate / N, and a random walk averaged over [0, T] has variance walk^2 T / 3.
  const double window_s = kSamples / config.rate_hz;
  const auto tolerance = [&](double density, double walk) {
    return 5.0 * std::sqrt(density * density * config.rate_hz / kSamples + walk * walk * window_s / 3.0);
  };
  const double force_tolerance = tolerance(config.accel_noise_density, config.accel_bias_random_walk);
  const double rate_tolerance = tolerance(config.gyro_noise_density, config.gyro_bias_random_walk);
  const Eigen::Vector3d gravity_up(0.0, 0.0, kStandardGravity_mps2);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(mean_force[axis], gravity_up[axis], force_tolerance) << "axis " << axis;
    EXPECT_NEAR(mean_rate[axis], config.initial_gyro_bias_radps[axis], rate_tolerance) << "axis " << axis;
  }
}

TEST(MotionImu, NoiselessMatchesAnalyticTrajectoryExactly) {
  AircraftTrajectoryConfig trajectory_config;
  trajectory_config.ship.sea = rough_sea_state();
  const AircraftTrajectory trajectory(trajectory_config);
  ImuModel imu(noiseless(), [&](double t) { return trajectory.body_in_world(t); });
  const Eigen::Vector3d g_W(0.0, 0.0, -kStandardGravity_mps2);
  for (const ImuSample& s : run(imu, 3000)) {
    const Kinematics body = trajectory.body_in_world(s.time_s);
    const Eigen::Vector3d expected_force = body.T_a_b.linear().transpose() * (body.acceleration_a - g_W);
    EXPECT_EQ(s.measured.specific_force_B, expected_force);
    EXPECT_EQ(s.measured.angular_rate_B, body.angular_velocity_b);
    EXPECT_EQ(s.measured.specific_force_B, s.truth.specific_force_B);
  }
}

TEST(MotionImu, TimestampsAreExactMultiplesOfThePeriod) {
  ImuModel imu(noiseless(), at_rest_on_level_deck());
  constexpr std::int64_t kPeriod_ns = 10'000'000;  // 100 Hz
  for (const ImuSample& s : run(imu, 100000)) {
    EXPECT_EQ(std::llround(s.time_s * 1e9), s.index * kPeriod_ns);
  }
}

TEST(MotionImu, WhiteNoiseStdMatchesDensityTimesSqrtRate) {
  ImuConfig config;
  config.accel_bias_random_walk = config.gyro_bias_random_walk = 0.0;  // white noise only
  config.turn_on_accel_bias_sigma_mps2 = config.turn_on_gyro_bias_sigma_radps = 0.0;
  ImuModel imu(config, at_rest_on_level_deck());
  constexpr int kSamples = 20000;
  Eigen::Vector3d force_sq = Eigen::Vector3d::Zero(), rate_sq = Eigen::Vector3d::Zero();
  for (const ImuSample& s : run(imu, kSamples)) {
    force_sq += (s.measured.specific_force_B - s.truth.specific_force_B).cwiseAbs2();
    rate_sq += (s.measured.angular_rate_B - s.truth.angular_rate_B).cwiseAbs2();
  }
  const double expected_force_std = config.accel_noise_density * std::sqrt(config.rate_hz);
  const double expected_rate_std = config.gyro_noise_density * std::sqrt(config.rate_hz);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(std::sqrt(force_sq[axis] / kSamples), expected_force_std, 0.1 * expected_force_std);
    EXPECT_NEAR(std::sqrt(rate_sq[axis] / kSamples), expected_rate_std, 0.1 * expected_rate_std);
  }
}

TEST(MotionImu, BiasRandomWalkGrowsWithSqrtTime) {
  // Across independent seeds the gyro bias after T seconds has std walk * sqrt(T).
  constexpr int kRuns = 400, kSamples = 1000;
  ImuConfig config;
  double sum_sq = 0.0;
  for (int run_index = 0; run_index < kRuns; ++run_index) {
    config.seed = static_cast<std::uint64_t>(run_index) + 100;
    ImuModel imu(config, at_rest_on_level_deck());
    const std::vector<ImuSample> samples = run(imu, kSamples + 1);
    sum_sq += (samples.back().gyro_bias_radps - samples.front().gyro_bias_radps).squaredNorm() / 3.0;
  }
  const double expected_std = config.gyro_bias_random_walk * std::sqrt(kSamples / config.rate_hz);
  EXPECT_NEAR(std::sqrt(sum_sq / kRuns), expected_std, 0.1 * expected_std);
}

TEST(MotionImu, TurnOnBiasIsDrawnPerSeedWithItsSigma) {
  // Across seeds the bias at the first sample spreads by the turn-on sigma around the initial
  // bias; the same seed powers up with the same bias.
  constexpr int kRuns = 400;
  ImuConfig config;
  config.initial_accel_bias_mps2 = {0.01, 0.0, -0.01};
  Eigen::Vector3d accel_mean = Eigen::Vector3d::Zero(), gyro_mean = Eigen::Vector3d::Zero();
  double accel_sq = 0.0, gyro_sq = 0.0;
  for (int run_index = 0; run_index < kRuns; ++run_index) {
    config.seed = static_cast<std::uint64_t>(run_index) + 7;
    ImuModel imu(config, at_rest_on_level_deck());
    const ImuSample first = imu.next();
    const Eigen::Vector3d da = first.accel_bias_mps2 - config.initial_accel_bias_mps2;
    const Eigen::Vector3d dg = first.gyro_bias_radps - config.initial_gyro_bias_radps;
    accel_mean += da / kRuns;
    gyro_mean += dg / kRuns;
    accel_sq += da.squaredNorm() / 3.0;
    gyro_sq += dg.squaredNorm() / 3.0;
  }
  // 3-axis RMS over 400 runs: within 10 % of sigma; the mean within 4 sigma / sqrt(400).
  EXPECT_NEAR(std::sqrt(accel_sq / kRuns), config.turn_on_accel_bias_sigma_mps2, 0.1 * config.turn_on_accel_bias_sigma_mps2);
  EXPECT_NEAR(std::sqrt(gyro_sq / kRuns), config.turn_on_gyro_bias_sigma_radps, 0.1 * config.turn_on_gyro_bias_sigma_radps);
  EXPECT_LT(accel_mean.cwiseAbs().maxCoeff(), 0.2 * config.turn_on_accel_bias_sigma_mps2);
  EXPECT_LT(gyro_mean.cwiseAbs().maxCoeff(), 0.2 * config.turn_on_gyro_bias_sigma_radps);
  ImuModel a(config, at_rest_on_level_deck()), b(config, at_rest_on_level_deck());
  EXPECT_EQ(a.next().gyro_bias_radps, b.next().gyro_bias_radps);
}

TEST(MotionImu, SameSeedIdenticalDifferentSeedDifferent) {
  ImuConfig config;
  ImuModel a(config, at_rest_on_level_deck()), b(config, at_rest_on_level_deck());
  config.seed += 1;
  ImuModel c(config, at_rest_on_level_deck());
  const std::vector<ImuSample> sa = run(a, 500), sb = run(b, 500), sc = run(c, 500);
  int differing = 0;
  for (std::size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i].measured.specific_force_B, sb[i].measured.specific_force_B);
    EXPECT_EQ(sa[i].measured.angular_rate_B, sb[i].measured.angular_rate_B);
    differing += sa[i].measured.specific_force_B != sc[i].measured.specific_force_B ? 1 : 0;
  }
  EXPECT_EQ(differing, static_cast<int>(sa.size()));
}

}  // namespace
}  // namespace deckloc::sim::motion
