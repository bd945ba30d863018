// The motion models' analytic derivatives against central finite differences of their own poses
// and velocities: ship, taxi, shake, a full 6-DoF vibration and the composed trajectory.
#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "sim_hal/motion/aircraft_trajectory.hpp"
#include "sim_hal/motion/seeded_vibration.hpp"

namespace deckloc::sim::motion {
namespace {

// Step small enough that truncation error (~h^2/6 times the third derivative, at most ~1e3 for
// 5 Hz shake) is ~1e-7, large enough that rounding (~1e-16 |x| / h) stays below 1e-8.
constexpr double kStep_s = 1e-5;
constexpr double kFirstDerivativeTolerance = 2e-6;
constexpr double kSecondDerivativeTolerance = 2e-5;

using MotionAt = std::function<Kinematics(double)>;

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// Compares every analytic derivative at t with the central difference of the quantity it
// differentiates.
void expect_derivatives_match(const MotionAt& motion, double t) {
  SCOPED_TRACE(testing::Message() << "t = " << t);
  const Kinematics now = motion(t), before = motion(t - kStep_s), after = motion(t + kStep_s);
  const double two_h = 2.0 * kStep_s;

  const Eigen::Vector3d velocity = (after.T_a_b.translation() - before.T_a_b.translation()) / two_h;
  const Eigen::Vector3d acceleration = (after.velocity_a - before.velocity_a) / two_h;
  // R(t-h)^T R(t+h) = exp(2 h w(t) + O(h^3)) for the body-frame rate w.
  const Eigen::Vector3d angular_velocity =
      rotation_log(before.T_a_b.linear().transpose() * after.T_a_b.linear()) / two_h;
  const Eigen::Vector3d angular_acceleration =
      (after.angular_velocity_b - before.angular_velocity_b) / two_h;

  EXPECT_LT((velocity - now.velocity_a).norm(), kFirstDerivativeTolerance);
  EXPECT_LT((angular_velocity - now.angular_velocity_b).norm(), kFirstDerivativeTolerance);
  EXPECT_LT((acceleration - now.acceleration_a).norm(), kSecondDerivativeTolerance);
  EXPECT_LT((angular_acceleration - now.angular_acceleration_b).norm(), kSecondDerivativeTolerance);
}

// Sample times spread over [0, end] that stay clear of the taxi's steps in acceleration and yaw
// rate, where a central difference straddles two one-sided derivatives.
std::vector<double> smooth_sample_times(double end_s, const std::vector<double>& avoid) {
  constexpr double kSpacing_s = 0.731;  // incommensurate with the models' periods
  constexpr double kClearance_s = 10.0 * kStep_s;
  std::vector<double> times;
  for (double t = 0.05; t < end_s; t += kSpacing_s) {
    const bool near_step = std::any_of(avoid.begin(), avoid.end(),
                                       [t](double d) { return std::abs(t - d) < kClearance_s; });
    if (!near_step) times.push_back(t);
  }
  return times;
}

TEST(MotionDerivatives, RoughSeaShipMatchesFiniteDifferences) {
  ShipMotionConfig config;
  config.sea = rough_sea_state();
  config.sea.roll_deg.push_back({0.8, 15.0, 0.4});  // a second swell, non-zero phases
  config.sea.pitch_deg.front().phase_rad = 1.1;
  config.heading_deg = 35.0;
  const ShipMotion ship(config);
  for (double t : smooth_sample_times(60.0, {})) {
    expect_derivatives_match([&](double s) { return ship.deck_in_world(s); }, t);
  }
}

TEST(MotionDerivatives, TaxiMatchesFiniteDifferencesAwayFromSteps) {
  const TaxiPath taxi(TaxiPathConfig{});
  const std::vector<double> times = smooth_sample_times(taxi.duration_s(), taxi.discontinuity_times());
  ASSERT_GT(times.size(), 50u);
  for (double t : times) {
    expect_derivatives_match([&](double s) { return taxi.body_in_deck(s); }, t);
  }
}

TEST(MotionDerivatives, SixAxisVibrationMatchesFiniteDifferences) {
  VibrationSpec spec;
  spec.rotation_amplitude_deg = {2.0, 3.0, 4.0};  // large enough that Euler coupling terms matter
  spec.translation_amplitude_m = {0.01, 0.02, 0.03};
  spec.seed = 7;
  const SeededVibration vibration(spec, "test vibration");
  for (double t : smooth_sample_times(10.0, {})) {
    expect_derivatives_match([&](double s) { return vibration.at(s); }, t);
  }
}

TEST(MotionDerivatives, ShakenTaxiMatchesFiniteDifferences) {
  AircraftTrajectoryConfig config;
  config.shake.shake_scale = 3.0;
  const AircraftTrajectory trajectory(config);
  for (double t : smooth_sample_times(trajectory.taxi().duration_s(),
                                      trajectory.taxi().discontinuity_times())) {
    expect_derivatives_match([&](double s) { return trajectory.body_in_deck(s); }, t);
  }
}

TEST(MotionDerivatives, ComposedWorldTrajectoryMatchesFiniteDifferences) {
  AircraftTrajectoryConfig config;
  config.ship.sea = rough_sea_state();
  config.ship.sea.roll_deg.front().phase_rad = 0.7;
  config.ship.heading_deg = -20.0;
  config.shake.shake_scale = 2.0;
  const AircraftTrajectory trajectory(config);
  for (double t : smooth_sample_times(trajectory.taxi().duration_s(),
                                      trajectory.taxi().discontinuity_times())) {
    expect_derivatives_match([&](double s) { return trajectory.body_in_world(s); }, t);
  }
}

}  // namespace
}  // namespace deckloc::sim::motion
