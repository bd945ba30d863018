#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "sim_hal/motion/airframe_shake.hpp"
#include "sim_hal/motion/angles.hpp"

namespace deckloc::sim::motion {
namespace {

constexpr double kWindow_s = 120.0;
constexpr double kSampleStep_s = 0.002;  // 500 Hz, well above the 5 Hz band edge

struct AxisStatistics {
  double max_abs = 0.0, mean = 0.0, rms = 0.0, rms_rate = 0.0;
};

// Roll (axis 0) and pitch (axis 1) in radians, heave (axis 2) in metres, over a long window.
AxisStatistics statistics(const AirframeShake& shake, int axis) {
  AxisStatistics s;
  int n = 0;
  for (double t = 0.0; t < kWindow_s; t += kSampleStep_s, ++n) {
    const Kinematics k = shake.body_in_taxi_frame(t);
    const Eigen::Matrix3d R = k.T_a_b.linear();
    const double roll = std::atan2(R(2, 1), R(2, 2)), pitch = -std::asin(R(2, 0));
    const double value = axis == 0 ? roll : axis == 1 ? pitch : k.T_a_b.translation().z();
    // For a small rotation the body rate is the roll / pitch rate to first order.
    const double rate = axis == 2 ? k.velocity_a.z() : k.angular_velocity_b[axis];
    s.max_abs = std::max(s.max_abs, std::abs(value));
    s.mean += value;
    s.rms += value * value;
    s.rms_rate += rate * rate;
  }
  s.mean /= n;
  s.rms = std::sqrt(s.rms / n);
  s.rms_rate = std::sqrt(s.rms_rate / n);
  return s;
}

TEST(MotionShake, AmplitudeBoundedZeroMeanAndInBand) {
  AirframeShakeConfig config;
  config.shake_scale = 2.0;
  const AirframeShake shake(config);
  const double bound[3] = {deg_to_rad(2.0 * config.roll_amplitude_deg),
                           deg_to_rad(2.0 * config.pitch_amplitude_deg), 2.0 * config.heave_amplitude_m};
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE(testing::Message() << "axis " << axis);
    const AxisStatistics s = statistics(shake, axis);
    EXPECT_LE(s.max_abs, bound[axis] * (1.0 + 1e-9));
    EXPECT_GE(s.max_abs, 0.5 * bound[axis]);  // the components do line up now and then
    EXPECT_LT(std::abs(s.mean), 0.01 * bound[axis]);
    // For a sum of sinusoids, rms(rate) / rms(value) is an energy-weighted mean angular frequency,
    // so it lies inside the band exactly when the content does.
    const double mean_omega = s.rms_rate / s.rms;
    EXPECT_GE(mean_omega, kTwoPi * config.min_frequency_hz);
    EXPECT_LE(mean_omega, kTwoPi * config.max_frequency_hz);
  }
}

TEST(MotionShake, NoYawOrHorizontalMotion) {
  const AirframeShake shake(AirframeShakeConfig{});
  for (double t = 0.0; t < 5.0; t += 0.037) {
    const Kinematics k = shake.body_in_taxi_frame(t);
    EXPECT_EQ(k.T_a_b.translation().head<2>().norm(), 0.0);
    EXPECT_NEAR(std::atan2(k.T_a_b.linear()(1, 0), k.T_a_b.linear()(0, 0)), 0.0, 1e-12);
  }
}

TEST(MotionShake, ZeroScaleIsRigidAndSeedsDiffer) {
  AirframeShakeConfig off;
  off.shake_scale = 0.0;
  EXPECT_TRUE(AirframeShake(off).body_in_taxi_frame(1.234).T_a_b.isApprox(Eigen::Isometry3d::Identity()));

  AirframeShakeConfig a, b;
  b.seed = a.seed + 1;
  const double t = 2.5;
  EXPECT_TRUE(AirframeShake(a).body_in_taxi_frame(t).T_a_b.isApprox(AirframeShake(a).body_in_taxi_frame(t).T_a_b, 0.0));
  EXPECT_FALSE(AirframeShake(a).body_in_taxi_frame(t).T_a_b.isApprox(AirframeShake(b).body_in_taxi_frame(t).T_a_b, 1e-9));
}

TEST(MotionShake, RejectsNegativeScaleAndBadBand) {
  AirframeShakeConfig negative;
  negative.shake_scale = -1.0;
  EXPECT_THROW(AirframeShake{negative}, std::invalid_argument);
  AirframeShakeConfig inverted_band;
  inverted_band.min_frequency_hz = 6.0;
  EXPECT_THROW(AirframeShake{inverted_band}, std::invalid_argument);
}

}  // namespace
}  // namespace deckloc::sim::motion
