// Deskew with the gyro's rotation within the sweep (estimation/lidar_odometry/inertial_deskew.hpp):
// a sweep taken while the airframe rocks on its gear (its roll and pitch rates reverse within the
// sweep) is brought back to the static scan, where the constant-velocity deskew, even with the
// sweep's exact whole motion, leaves it bent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "estimation/lidar_odometry/deskew.hpp"
#include "estimation/lidar_odometry/feature_extraction.hpp"
#include "estimation/lidar_odometry/inertial_deskew.hpp"
#include "estimation/lidar_odometry/lidar_odometry.hpp"
#include "tests/unit/lidar_odometry_test_scene.hpp"

namespace deckloc::est::lo {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kImuPeriodS = 0.01;  // 100 Hz, as the simulator's IMU

// The body taxis at 2 m/s along x and rocks: roll and pitch of 0.5 degrees at 5 and 4 Hz (the
// top of the airframe's band), about the body origin on the floor.
Eigen::Isometry3d rocking_body(double t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const double roll = 0.5 * kDegToRad * std::sin(2 * kPi * 5.0 * t + 0.3);
  const double pitch = 0.5 * kDegToRad * std::sin(2 * kPi * 4.0 * t + 1.1);
  T.linear() = (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(2.0 * t, 0, 0);
  return T;
}

// The lidar on the fuselage, 2 m ahead of the body origin and 3.2 m up (the scenarios' mount).
Eigen::Isometry3d body_lidar() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(2.0, 0, 3.2);
  return T;
}

// The ship turning in inertial space (rough sea: ~2 degrees/s of roll and pitch rate), in the
// deck frame: the gyro reads it, the deck (the scene) does not show it.
const Eigen::Vector3d kShipRateRadps = Eigen::Vector3d(1.5, -1.2, 0.3) * kDegToRad;

// Samples of an IMU at the body origin with the body's axes, each the mean rate over its period
// (sample i holds over [t_i, t_i+1), as InertialSamples are read), on a deck turning at ship_rate.
InertialSamples imu_samples(double from_s, double to_s,
                            const Eigen::Vector3d& ship_rate = Eigen::Vector3d::Zero()) {
  InertialSamples out;
  for (double t = from_s; t < to_s; t += kImuPeriodS) {
    const Eigen::Matrix3d ship_turn =
        ship_rate.norm() > 0
            ? Eigen::AngleAxisd(ship_rate.norm() * kImuPeriodS, ship_rate.normalized())
                  .toRotationMatrix()
            : Eigen::Matrix3d::Identity();
    const Eigen::AngleAxisd step(rocking_body(t).linear().transpose() * ship_turn *
                                 rocking_body(t + kImuPeriodS).linear());
    InertialSample s;
    s.t_s = t;
    s.angular_rate_radps = step.axis() * step.angle() / kImuPeriodS;
    // The origin moves at constant velocity: the specific force is gravity's reaction.
    s.specific_force_mps2 = rocking_body(t + 0.5 * kImuPeriodS).linear().transpose() *
                            Eigen::Vector3d(0, 0, kStandardGravityMps2);
    out.push_back(s);
  }
  return out;
}

struct RockingSweep {
  test::Scene scene = test::rich_scene();
  test::LidarModel model;
  Eigen::Isometry3d T0;      // the lidar at the sweep's start
  Eigen::Isometry3d motion;  // T_{L(0) L(T)}, exact
  FeatureSet features;
};

RockingSweep rocking_sweep(double start_s) {
  RockingSweep r;
  const test::PoseAt lidar_at = [](double t) { return rocking_body(t) * body_lidar(); };
  const LidarSweep sweep = test::cast_sweep(r.scene, r.model, start_s, lidar_at);
  r.T0 = lidar_at(start_s);
  r.motion = r.T0.inverse() * lidar_at(start_s + r.model.sweep_s);
  FeatureExtractor extractor(FeatureConfig{}, 64, sweep.points.size());
  extractor.extract(sweep.points, r.features);
  return r;
}

// The 95th percentile of the planar targets' distances to the scene's surfaces: the few points
// near a box's rim, which a small error moves off the box altogether, are left out.
double planar_error_p95(const RockingSweep& r) {
  std::vector<double> d;
  d.reserve(r.features.plane_targets.size());
  for (const Feature& p : r.features.plane_targets) d.push_back(r.scene.distance(r.T0 * p.p));
  const auto at = d.begin() + static_cast<long>(0.95 * static_cast<double>(d.size()));
  std::nth_element(d.begin(), at, d.end());
  return *at;
}

TEST(InertialDeskew, BringsARockingSweepBackWhereConstantVelocityLeavesItBent) {
  constexpr double kStart = 0.37;
  RockingSweep r = rocking_sweep(kStart);
  deskew(r.features, r.motion, r.model.sweep_s);
  const double constant_velocity_error = planar_error_p95(r);

  InertialSweepProfile profile;
  ASSERT_TRUE(profile.build(imu_samples(kStart - 0.05, kStart + 0.15), kStart, r.model.sweep_s,
                            body_lidar(), 0.05));
  deskew(r.features, profile, r.motion, Eigen::Quaterniond::Identity(), r.model.sweep_s);
  const double inertial_error = planar_error_p95(r);
  RecordProperty("constant_velocity_error_mm", std::to_string(constant_velocity_error * 1e3));
  RecordProperty("inertial_error_mm", std::to_string(inertial_error * 1e3));
  // Measured: 274 mm at constant velocity, 3.2 mm with the gyro. What is left is the 100 Hz
  // samples' held rate within each 10 ms (0.8 mm with the same test at 1 kHz).
  EXPECT_GT(constant_velocity_error, 0.03)
      << "the rocking did not bend the sweep: the test would prove nothing";
  EXPECT_LT(inertial_error, 5e-3);
  EXPECT_LT(inertial_error, 0.05 * constant_velocity_error);
}

TEST(InertialDeskew, TheCorrectionTakesOffTheShipsTurnThatTheGyroReads) {
  constexpr double kStart = 0.37;
  RockingSweep r = rocking_sweep(kStart);
  InertialSweepProfile profile;
  ASSERT_TRUE(profile.build(imu_samples(kStart - 0.05, kStart + 0.15, kShipRateRadps), kStart,
                            r.model.sweep_s, body_lidar(), 0.05));
  deskew(r.features, profile, r.motion, Eigen::Quaterniond::Identity(), r.model.sweep_s);
  const double uncorrected = planar_error_p95(r);
  // The correction the odometry takes from its last solved interval; here the sweep's own truth.
  const Eigen::Quaterniond correction =
      profile.sweep_rotation().inverse() * Eigen::Quaterniond(r.motion.linear());
  deskew(r.features, profile, r.motion, correction, r.model.sweep_s);
  const double corrected = planar_error_p95(r);
  RecordProperty("uncorrected_error_mm", std::to_string(uncorrected * 1e3));
  RecordProperty("corrected_error_mm", std::to_string(corrected * 1e3));
  EXPECT_GT(uncorrected, 0.01) << "the ship's turn did not show: the test would prove nothing";
  EXPECT_LT(corrected, 5e-3);
  const Eigen::Isometry3d end = profile.at(1.0, r.motion, correction);
  EXPECT_LT(Eigen::AngleAxisd(end.linear().transpose() * r.motion.linear()).angle(), 1e-9);
  EXPECT_LT((end.translation() - r.motion.translation()).norm(), 1e-9);
}

TEST(InertialDeskew, TheProfileEndsAtTheSweepsMotion) {
  constexpr double kStart = 1.21;
  const RockingSweep r = rocking_sweep(kStart);
  InertialSweepProfile profile;
  ASSERT_TRUE(profile.build(imu_samples(kStart - 0.05, kStart + 0.15), kStart, r.model.sweep_s,
                            body_lidar(), 0.05));
  const Eigen::Isometry3d end = profile.at(1.0, r.motion);
  EXPECT_LT((end.translation() - r.motion.translation()).norm(), 1e-9);
  EXPECT_LT(Eigen::AngleAxisd(end.linear().transpose() * r.motion.linear()).angle(),
            1e-4 * kDegToRad);
  const Eigen::Isometry3d start = profile.at(0.0, r.motion);
  EXPECT_LT(start.translation().norm(), 1e-12);
  EXPECT_LT(Eigen::AngleAxisd(start.linear()).angle(), 1e-12);
}

TEST(InertialDeskew, SamplesThatDoNotCoverTheSweepGiveNoProfile) {
  InertialSweepProfile profile;
  // Samples that end at the sweep's start leave its 100 ms uncovered (50 ms of gap allowed).
  EXPECT_FALSE(profile.build(imu_samples(-0.05, 0.0), 0.0, 0.1, body_lidar(), 0.05));
  EXPECT_FALSE(profile.valid());
  EXPECT_TRUE(profile.build(imu_samples(-0.05, 0.15), 0.0, 0.1, body_lidar(), 0.05));
  EXPECT_FALSE(profile.build(InertialSamples{}, 0.0, 0.1, body_lidar(), 0.05));
  EXPECT_FALSE(profile.valid());
}

// The whole odometry over 2 s of rocking: the attitude of every sweep against the truth, deskewed
// with the gyro or at constant velocity (the IMU-aided prediction in both).
double attitude_error_rms_deg(bool inertial_deskew,
                              const Eigen::Vector3d& ship_rate = Eigen::Vector3d::Zero()) {
  constexpr int kSweeps = 20;
  const test::Scene scene = test::rich_scene();
  const test::LidarModel model;
  const test::PoseAt lidar_at = [](double t) { return rocking_body(t) * body_lidar(); };
  const InertialSamples imu = imu_samples(-0.2, kSweeps * model.sweep_s + 0.2, ship_rate);
  LidarOdometryConfig config;
  config.max_points = 40000;
  config.max_rings = 64;
  config.inertial.enabled = true;
  config.inertial.deskew = inertial_deskew;
  config.inertial.T_imu_lidar = body_lidar();
  // The map frame is the lidar's at the first sweep: gravity in it.
  config.inertial.gravity_map_mps2 =
      lidar_at(0).linear().transpose() * Eigen::Vector3d(0, 0, -kStandardGravityMps2);
  LidarOdometry lo(config);
  double sum = 0;
  int n = 0;
  for (int k = 0; k < kSweeps; ++k) {
    const double t = k * model.sweep_s;
    const OdometryStep& step = lo.process(test::cast_sweep(scene, model, t, lidar_at), &imu);
    EXPECT_EQ(step.inertial_deskew, inertial_deskew) << "sweep " << k;
    const Eigen::Isometry3d truth = lidar_at(0).inverse() * lidar_at(t);
    const double e =
        Eigen::AngleAxisd(truth.linear().transpose() * step.T_map_lidar.linear()).angle() /
        kDegToRad;
    sum += e * e;
    ++n;
  }
  return std::sqrt(sum / n);
}

TEST(InertialDeskew, TheOdometryFollowsTheRockingWithIt) {
  const double with_gyro = attitude_error_rms_deg(true);
  const double constant_velocity = attitude_error_rms_deg(false);
  RecordProperty("attitude_rms_deg_with_gyro", std::to_string(with_gyro));
  RecordProperty("attitude_rms_deg_constant_velocity", std::to_string(constant_velocity));
  EXPECT_LT(with_gyro, 0.5 * constant_velocity);
  // On a turning ship the gyro reads its turn as well; the odometry takes it off.
  const double on_a_turning_ship = attitude_error_rms_deg(true, kShipRateRadps);
  RecordProperty("attitude_rms_deg_with_gyro_turning_ship", std::to_string(on_a_turning_ship));
  EXPECT_LT(on_a_turning_ship, 0.5 * constant_velocity);
}

}  // namespace
}  // namespace deckloc::est::lo
