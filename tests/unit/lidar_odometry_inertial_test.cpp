// The IMU-aided prediction of the lidar odometry: rotation and velocity change integrated from
// samples, and the odometry following an accelerating rig along a corridor, whose scene leaves the
// motion along it unconstrained, or nearly so.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "estimation/lidar_odometry/inertial_prediction.hpp"
#include "estimation/lidar_odometry/lidar_odometry.hpp"
#include "tests/unit/lidar_odometry_test_scene.hpp"

namespace deckloc::est::lo {
namespace {

constexpr double kImuPeriodS = 0.01;
constexpr double kMaxGapS = 0.05;
const Eigen::Vector3d kGravity(0, 0, -kStandardGravityMps2);

Eigen::Matrix3d yaw_rotation(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// A body turning at a constant rate `w` (body frame) from R0 at t = 0, its origin accelerating at
// `a_map`: what a perfect IMU reads every period over [from_s, to_s].
InertialSamples turning_body(const Eigen::Vector3d& w, const Eigen::Vector3d& a_map, double from_s, double to_s) {
  InertialSamples s;
  for (double t = from_s; t <= to_s + 1e-9; t += kImuPeriodS) {
    const double angle = w.norm() * t;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix();
    InertialSample x;
    x.t_s = t;
    x.angular_rate_radps = w;
    x.specific_force_mps2 = R.transpose() * (a_map - kGravity);
    s.push_back(x);
  }
  return s;
}

TEST(InertialPrediction, RotationAtAConstantRateIsExact) {
  const Eigen::Vector3d w(0.1, -0.2, 0.3);
  const InertialSamples s = turning_body(w, Eigen::Vector3d::Zero(), 0.0, 1.0);
  Eigen::Matrix3d R;
  // The interval starts and ends between samples.
  ASSERT_TRUE(body_rotation(s, 0.013, 0.117, kMaxGapS, R));
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(w.norm() * 0.104, w.normalized()).toRotationMatrix();
  EXPECT_LT((R - expected).norm(), 1e-12);
}

TEST(InertialPrediction, VelocityChangeInATurnIsTheAccelerationOverTheInterval) {
  // 15 degrees/s of yaw while speeding up at 0.8 m/s^2 along the map's x.
  const Eigen::Vector3d w(0, 0, 15.0 * 3.14159265358979323846 / 180.0);
  const Eigen::Vector3d a(0.8, 0.0, 0.0);
  const InertialSamples s = turning_body(w, a, 0.0, 2.0);
  const double t0 = 0.505, t1 = 0.655, t_ref = 0.6;
  Eigen::Vector3d dv;
  ASSERT_TRUE(velocity_change(s, t0, t1, t_ref, yaw_rotation(w.z() * t_ref), Eigen::Vector3d::Zero(), kGravity,
                              kMaxGapS, dv));
  EXPECT_LT((dv - a * (t1 - t0)).norm(), 1e-9) << dv.transpose();
}

TEST(InertialPrediction, VelocityChangeOfALeverArmInATurn) {
  // The body's origin stands still and turns; a point 2 m ahead and 3 m up moves on a circle.
  const Eigen::Vector3d w(0, 0, 0.5);
  const Eigen::Vector3d lever(2.0, 0.0, 3.0);
  const InertialSamples s = turning_body(w, Eigen::Vector3d::Zero(), 0.0, 2.0);
  const double t0 = 0.2, t1 = 0.9;
  Eigen::Vector3d dv;
  ASSERT_TRUE(velocity_change(s, t0, t1, t0, yaw_rotation(w.z() * t0), lever, kGravity, kMaxGapS, dv));
  const auto velocity = [&](double t) { return Eigen::Vector3d(yaw_rotation(w.z() * t) * w.cross(lever)); };
  EXPECT_LT((dv - (velocity(t1) - velocity(t0))).norm(), 1e-9) << dv.transpose();
}

TEST(InertialPrediction, AnIntervalTheSamplesDoNotCoverIsRefused) {
  InertialSamples s = turning_body(Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d::Zero(), 0.0, 1.0);
  Eigen::Matrix3d R;
  Eigen::Vector3d dv;
  EXPECT_FALSE(body_rotation(InertialSamples{}, 0.1, 0.2, kMaxGapS, R));
  EXPECT_FALSE(body_rotation(s, 0.9, 1.2, kMaxGapS, R));    // past the last sample
  EXPECT_FALSE(body_rotation(s, -0.2, 0.1, kMaxGapS, R));   // before the first
  EXPECT_FALSE(body_rotation(s, 0.3, 0.2, kMaxGapS, R));    // backwards
  EXPECT_FALSE(velocity_change(s, 0.2, 0.3, 0.4, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), kGravity,
                               kMaxGapS, dv));               // reference time outside the interval
  s.erase(s.begin() + 40, s.begin() + 50);                   // 0.4-0.5 s missing: a 0.11 s gap
  EXPECT_FALSE(body_rotation(s, 0.35, 0.55, kMaxGapS, R));
  EXPECT_TRUE(body_rotation(s, 0.55, 0.75, kMaxGapS, R));
}

// The odometry as these tests run it: room for the synthetic scans' points and rings.
LidarOdometryConfig test_config() {
  LidarOdometryConfig c;
  c.max_points = 40000;
  c.max_rings = 64;
  return c;
}

// A rig 2 m up in a corridor (floor and walls along x), at rest over the first sweep and then
// speeding up at 1 m/s^2 along it: nothing in the scene constrains the motion along x. (The
// second sweep's guess is "standing still", which is then right.)
constexpr double kAccelerationMps2 = 1.0;
constexpr double kStartsMovingS = 0.1;
constexpr double kHeightM = 2.0;
constexpr int kSweeps = 30;

struct CorridorRun {
  double along_error_m = 0;     // final position along the corridor against the truth
  int inertial_sweeps = 0;      // sweeps whose guess came from the IMU
  bool degenerate_at_end = false;
};

// The rig's lidar pose at t: at rest, then speeding up along x.
Eigen::Isometry3d accelerating_rig(double t) {
  const double s = t > kStartsMovingS ? t - kStartsMovingS : 0.0;
  return test::pose_xyz_yaw(0.5 * kAccelerationMps2 * s * s, 0, kHeightM, 0);
}

// What a perfect IMU on that rig reads over the run, in its own axes (T_imu_lidar: the lidar's
// mount in the IMU frame).
InertialSamples accelerating_rig_samples(const test::LidarModel& model,
                                         const Eigen::Isometry3d& T_imu_lidar) {
  InertialSamples imu;
  for (double t = -0.2; t <= kSweeps * model.sweep_s + 1e-9; t += kImuPeriodS) {
    InertialSample x;
    x.t_s = t;
    // The rig does not rotate: every point of it has the lidar's acceleration.
    const Eigen::Vector3d f_lidar(t >= kStartsMovingS - 1e-9 ? kAccelerationMps2 : 0.0, 0, kStandardGravityMps2);
    x.specific_force_mps2 = T_imu_lidar.linear() * f_lidar;
    imu.push_back(x);
  }
  return imu;
}

CorridorRun run_corridor(bool with_imu,
                         const Eigen::Isometry3d& T_imu_lidar = Eigen::Isometry3d::Identity()) {
  test::Scene corridor;
  corridor.walls_y = {-4.0, 4.0};
  const test::LidarModel model;
  const test::PoseAt rig = accelerating_rig;
  const InertialSamples imu = accelerating_rig_samples(model, T_imu_lidar);
  LidarOdometryConfig config = test_config();
  config.inertial.enabled = with_imu;  // the lidar frame is the map frame at the start: level
  config.inertial.T_imu_lidar = T_imu_lidar;
  LidarOdometry lo(config);
  CorridorRun r;
  for (int k = 0; k < kSweeps; ++k) {
    const OdometryStep& step = lo.process(test::cast_sweep(corridor, model, k * model.sweep_s, rig), &imu);
    r.inertial_sweeps += step.inertial_prediction ? 1 : 0;
    r.degenerate_at_end = step.health.state == HealthState::kDegenerate;
    r.along_error_m = step.T_map_lidar.translation().x() - rig(k * model.sweep_s).translation().x();
  }
  return r;
}

TEST(LidarOdometryInertial, FollowsAnAccelerationTheSceneCannotSee) {
  const CorridorRun with_imu = run_corridor(true);
  const CorridorRun without = run_corridor(false);
  // Both are degenerate along the corridor. Without the IMU the along-corridor motion stays at
  // the prediction of the second sweep, standing still: the truth has moved 0.5 * 1 * 2.8^2 m.
  EXPECT_TRUE(with_imu.degenerate_at_end);
  EXPECT_TRUE(without.degenerate_at_end);
  EXPECT_EQ(without.inertial_sweeps, 0);
  EXPECT_GT(std::abs(without.along_error_m), 3.0);
  // With it every sweep from the third on is predicted from the samples, and the position follows.
  EXPECT_EQ(with_imu.inertial_sweeps, kSweeps - 2);
  EXPECT_LT(std::abs(with_imu.along_error_m), 0.05);
}

TEST(LidarOdometryInertial, TakesTheSamplesInTheImusOwnAxesWhereverItIsMounted) {
  // An IMU with forward-right-down axes (as avionics give them) 1.5 m behind and 2 m below the
  // lidar: its samples read gravity along its -z. Taken in the lidar's axes they would add 2 g.
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
  T_imu_lidar.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  T_imu_lidar.translation() = Eigen::Vector3d(1.5, 0.0, -2.0);
  const CorridorRun mounted = run_corridor(true, T_imu_lidar);
  EXPECT_EQ(mounted.inertial_sweeps, kSweeps - 2);
  EXPECT_LT(std::abs(mounted.along_error_m), 0.05);
}

// The same samples in other IMU axes, with the mount rotated to match, are the same prediction:
// two odometries on the same sweeps end at the same pose. The samples turn the rig (which the
// sweeps do not), so the attitude, the rotation guess and the lever arm all take part.
TEST(LidarOdometryInertial, RotatingTheImusAxesAndItsMountTogetherChangesNothing) {
  const test::Scene scene = test::rich_scene();
  const test::LidarModel model;
  const test::PoseAt rig = test::moving_pose(test::pose_xyz_yaw(0, 0, kHeightM, 0), 0.0, Eigen::Vector3d(3, 0, 0), 0.1);
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();  // lidar axes, 1 m behind, 2 m below
  T_imu_lidar.translation() = Eigen::Vector3d(1.0, 0.0, 2.0);
  Eigen::Isometry3d T_frd_lidar = Eigen::Isometry3d::Identity();  // forward-right-down axes there
  const Eigen::Matrix3d D = Eigen::Vector3d(1, -1, -1).asDiagonal();
  T_frd_lidar.linear() = D;
  T_frd_lidar.translation() = D * T_imu_lidar.translation();
  InertialSamples lidar_axes, frd_axes;
  for (double t = -0.2; t <= 1.0 + 1e-9; t += kImuPeriodS) {
    InertialSample x;
    x.t_s = t;
    x.specific_force_mps2 = Eigen::Vector3d(0.4 * std::sin(3 * t), 0.2, kStandardGravityMps2);
    x.angular_rate_radps = Eigen::Vector3d(0.01, -0.02, 0.05 * std::cos(2 * t));
    lidar_axes.push_back(x);
    x.specific_force_mps2 = D * x.specific_force_mps2;
    x.angular_rate_radps = D * x.angular_rate_radps;
    frd_axes.push_back(x);
  }
  LidarOdometryConfig config = test_config();
  config.inertial.enabled = true;
  LidarOdometryConfig frd_config = config;
  config.inertial.T_imu_lidar = T_imu_lidar;
  frd_config.inertial.T_imu_lidar = T_frd_lidar;
  LidarOdometry a(config), b(frd_config);
  int predicted = 0;
  for (int k = 0; k < 8; ++k) {
    const est::lo::LidarSweep sweep = test::cast_sweep(scene, model, k * model.sweep_s, rig);
    const OdometryStep sa = a.process(sweep, &lidar_axes);
    const OdometryStep sb = b.process(sweep, &frd_axes);
    EXPECT_EQ(sa.inertial_prediction, sb.inertial_prediction);
    predicted += sa.inertial_prediction ? 1 : 0;
    EXPECT_LT((sa.T_map_lidar.translation() - sb.T_map_lidar.translation()).norm(), 1e-9) << "sweep " << k;
    EXPECT_LT(Eigen::AngleAxisd(sa.T_map_lidar.linear().transpose() * sb.T_map_lidar.linear()).angle(), 1e-9);
  }
  EXPECT_EQ(predicted, 6);
}

TEST(LidarOdometryInertial, WithoutSamplesItPredictsAtConstantVelocity) {
  LidarOdometryConfig config = test_config();
  config.inertial.enabled = true;
  LidarOdometryConfig plain_config = config;
  plain_config.inertial.enabled = false;
  LidarOdometry with_empty(config), plain(plain_config);
  const test::Scene scene = test::rich_scene();
  const test::LidarModel model;
  const test::PoseAt rig = test::moving_pose(test::pose_xyz_yaw(0, 0, kHeightM, 0), 0.0, Eigen::Vector3d(3, 0, 0), 0.1);
  const InertialSamples none;
  for (int k = 0; k < 5; ++k) {
    const est::lo::LidarSweep sweep = test::cast_sweep(scene, model, k * model.sweep_s, rig);
    const OdometryStep a = with_empty.process(sweep, &none);
    const OdometryStep b = plain.process(sweep);
    EXPECT_FALSE(a.inertial_prediction);
    EXPECT_TRUE(a.T_map_lidar.isApprox(b.T_map_lidar, 1e-12)) << "sweep " << k;
  }
}

// The corridor with two low kerbs by its walls: along the corridor only the kerbs' ends
// constrain the motion, weakly (degenerate, but not unobserved). The rig and its perfect IMU
// are run_corridor's.
struct WeakCorridorRun {
  double along_error_m = 0;
  double weakest_map_eigenvalue = std::numeric_limits<double>::infinity();  // from the 4th sweep
  bool degenerate_throughout = true;                                        // from the 4th sweep
};

WeakCorridorRun run_weak_corridor(double unobserved_eigenvalue) {
  test::Scene scene;
  scene.walls_y = {-4.0, 4.0};
  scene.boxes.push_back({{10.0, 3.0, 0.0}, {13.0, 4.0, 0.3}});
  scene.boxes.push_back({{20.0, -4.0, 0.0}, {23.0, -3.0, 0.3}});
  const test::LidarModel model;
  const test::PoseAt rig = accelerating_rig;
  const InertialSamples imu = accelerating_rig_samples(model, Eigen::Isometry3d::Identity());
  LidarOdometryConfig config = test_config();
  config.inertial.enabled = true;
  config.degeneracy.unobserved_eigenvalue = unobserved_eigenvalue;
  LidarOdometry lo(config);
  WeakCorridorRun r;
  for (int k = 0; k < kSweeps; ++k) {
    const OdometryStep& step =
        lo.process(test::cast_sweep(scene, model, k * model.sweep_s, rig), &imu);
    if (k >= 3) {
      r.degenerate_throughout =
          r.degenerate_throughout && step.health.state == HealthState::kDegenerate;
      if (step.map_refined) {
        r.weakest_map_eigenvalue =
            std::min(r.weakest_map_eigenvalue, step.map_result.degeneracy.eigenvalues(0));
      }
    }
    r.along_error_m = step.T_map_lidar.translation().x() - rig(k * model.sweep_s).translation().x();
  }
  return r;
}

// Why every degenerate direction keeps its prediction (DegeneracyConfig::unobserved_eigenvalue):
// the scene's weak pull along the corridor is the nearest-neighbour association's toward the
// map's own pattern, and a solve left to weigh it against the prediction lags far behind.
TEST(LidarOdometryInertial, AWeaklyConstrainedCorridorKeepsThePrediction) {
  const DegeneracyConfig defaults;
  EXPECT_EQ(defaults.unobserved_eigenvalue, defaults.min_eigenvalue);
  const WeakCorridorRun kept = run_weak_corridor(defaults.unobserved_eigenvalue);
  const WeakCorridorRun weighed = run_weak_corridor(0.1);
  RecordProperty("along_error_m_kept", std::to_string(kept.along_error_m));
  RecordProperty("along_error_m_weighed", std::to_string(weighed.along_error_m));
  EXPECT_TRUE(kept.degenerate_throughout);
  EXPECT_TRUE(weighed.degenerate_throughout);
  // Degenerate, but above 0.1: the weighed solve did weigh the kerbs' pull.
  EXPECT_GT(weighed.weakest_map_eigenvalue, 0.1);
  EXPECT_LT(weighed.weakest_map_eigenvalue, defaults.min_eigenvalue);
  EXPECT_LT(std::abs(kept.along_error_m), 0.1);  // measured 0.06 m
  EXPECT_LT(weighed.along_error_m, -1.0);        // measured -2.2 m: it lags
}

}  // namespace
}  // namespace deckloc::est::lo
