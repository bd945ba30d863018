#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sim_hal/motion/angles.hpp"
#include "sim_hal/motion/taxi_path.hpp"

namespace deckloc::sim::motion {
namespace {

constexpr double kSampleStep_s = 0.01;
constexpr double kRounding = 1e-9;

double heading_of(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

double wrapped(double angle) { return std::remainder(angle, kTwoPi); }

std::string invalid_argument_message(const TaxiPathConfig& config) {
  try {
    TaxiPath path(config);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no exception";
}

TEST(MotionTaxiPath, StartsAndEndsAtRestOnTheEndWaypoints) {
  const TaxiPathConfig config;
  const TaxiPath taxi(config);
  const Kinematics start = taxi.body_in_deck(0.0), end = taxi.body_in_deck(taxi.duration_s());
  EXPECT_EQ(start.velocity_a.norm(), 0.0);
  EXPECT_EQ(end.velocity_a.norm(), 0.0);
  EXPECT_TRUE(start.T_a_b.translation().head<2>().isApprox(config.waypoints.front().position_D));
  EXPECT_LT((end.T_a_b.translation().head<2>() - config.waypoints.back().position_D).norm(), 1e-9);
  EXPECT_EQ(start.T_a_b.translation().z(), config.body_height_m);
  EXPECT_EQ(taxi.body_in_deck(-5.0).velocity_a.norm(), 0.0);  // waits before the start
  EXPECT_EQ(taxi.body_in_deck(taxi.duration_s() + 5.0).velocity_a.norm(), 0.0);
}

TEST(MotionTaxiPath, RespectsSegmentSpeedAndAccelerationLimitsAndReachesCruise) {
  const TaxiPathConfig config;
  const TaxiPath taxi(config);
  double previous_speed = 0.0, max_speed = 0.0;
  for (double t = kSampleStep_s; t <= taxi.duration_s(); t += kSampleStep_s) {
    const double speed = taxi.body_in_deck(t).velocity_a.norm();
    const double distance = taxi.speed_profile().at(t).distance_m;
    EXPECT_LE(speed, taxi.geometry().piece_at(distance).speed_limit_mps + kRounding) << "t = " << t;
    EXPECT_LE(std::abs(speed - previous_speed) / kSampleStep_s, config.max_acceleration_mps2 + 1e-6);
    previous_speed = speed;
    max_speed = std::max(max_speed, speed);
  }
  EXPECT_NEAR(max_speed, 2.5, 1e-9);  // the last, 40 m segment is long enough to reach 2.5 m/s
}

TEST(MotionTaxiPath, LengthIsSegmentsMinusFilletShortening) {
  const TaxiPathConfig config;  // two 90-degree corners
  const double radius = config.min_turn_radius_m;
  const double segments = 40.0 + 20.0 + 40.0;
  const double quarter_turn = kPi / 2.0;
  const double shortening_per_corner = 2.0 * radius * std::tan(quarter_turn / 2.0) - radius * quarter_turn;
  const TaxiPath taxi(config);
  EXPECT_NEAR(taxi.length_m(), segments - 2.0 * shortening_per_corner, 1e-9);
  EXPECT_NEAR(taxi.speed_profile().at(taxi.duration_s() - 1e-9).distance_m, taxi.length_m(), 1e-6);
}

TEST(MotionTaxiPath, HeadingIsContinuousAndTangent) {
  const TaxiPath taxi(TaxiPathConfig{});
  double previous_heading = heading_of(taxi.T_D_B(0.0));
  EXPECT_NEAR(previous_heading, 0.0, 1e-12);  // along the first segment, +x
  for (double t = kSampleStep_s; t <= taxi.duration_s(); t += kSampleStep_s) {
    const Kinematics body = taxi.body_in_deck(t);
    const double heading = heading_of(body.T_a_b);
    // Max yaw rate is v / r = 2.5 / 6 rad/s, so a step moves heading by well under 0.01 rad.
    EXPECT_LT(std::abs(wrapped(heading - previous_heading)), 0.01) << "t = " << t;
    if (body.velocity_a.norm() > 1e-3) {
      EXPECT_NEAR(wrapped(std::atan2(body.velocity_a.y(), body.velocity_a.x()) - heading), 0.0, 1e-9);
    }
    previous_heading = heading;
  }
  EXPECT_NEAR(heading_of(taxi.T_D_B(taxi.duration_s())), 0.0, 1e-9);  // left then right: bow again
}

TEST(MotionTaxiPath, TurnsNoTighterThanMinimumRadius) {
  TaxiPathConfig config;
  config.waypoints = {{{0.0, 0.0}, 3.0}, {{30.0, 0.0}, 1.0}, {{10.0, 15.0}, 2.0}, {{10.0, 40.0}, 0.0}};
  config.min_turn_radius_m = 5.0;
  const TaxiPath taxi(config);
  double tightest_curvature = 0.0;
  for (double t = kSampleStep_s; t < taxi.duration_s(); t += kSampleStep_s) {
    const Kinematics body = taxi.body_in_deck(t);
    const double speed = body.velocity_a.norm();
    if (speed < 1e-3) continue;
    tightest_curvature = std::max(tightest_curvature, std::abs(body.angular_velocity_b.z()) / speed);
  }
  EXPECT_LE(tightest_curvature, 1.0 / config.min_turn_radius_m + kRounding);
  EXPECT_NEAR(tightest_curvature, 1.0 / config.min_turn_radius_m, kRounding);  // the fillets use it
}

TEST(MotionTaxiPath, RejectsTooFewWaypoints) {
  TaxiPathConfig config;
  config.waypoints.resize(1);
  EXPECT_NE(invalid_argument_message(config).find("at least 2 waypoints, got 1"), std::string::npos);
}

TEST(MotionTaxiPath, RejectsNonPositiveSpeedNamingWaypoint) {
  TaxiPathConfig config;
  config.waypoints[2].speed_to_next_mps = -0.5;
  const std::string message = invalid_argument_message(config);
  EXPECT_NE(message.find("waypoint 2"), std::string::npos) << message;
  EXPECT_NE(message.find("-0.5"), std::string::npos) << message;
}

TEST(MotionTaxiPath, RejectsRadiusThatDoesNotFitNamingWaypoints) {
  TaxiPathConfig config;
  config.waypoints = {{{0.0, 0.0}, 2.0}, {{20.0, 0.0}, 2.0}, {{20.0, 5.0}, 2.0}, {{40.0, 5.0}, 0.0}};
  config.min_turn_radius_m = 6.0;  // each corner needs 6 m of the 5 m middle segment
  const std::string message = invalid_argument_message(config);
  EXPECT_NE(message.find("radius 6 m"), std::string::npos) << message;
  EXPECT_NE(message.find("waypoint 1 and waypoint 2"), std::string::npos) << message;
  EXPECT_NE(message.find("5 m long"), std::string::npos) << message;
}

TEST(MotionTaxiPath, RejectsCoincidentWaypoints) {
  TaxiPathConfig config;
  config.waypoints[1].position_D = config.waypoints[0].position_D;
  EXPECT_NE(invalid_argument_message(config).find("waypoint 1 coincides"), std::string::npos);
}

}  // namespace
}  // namespace deckloc::sim::motion
