// A known rigid motion between two synthetic sweeps is recovered (eqs. 14-16), by scan-to-scan
// and by scan-to-map, and a moving sweep is deskewed.
#include <gtest/gtest.h>

#include "estimation/lidar_odometry/deskew.hpp"
#include "estimation/lidar_odometry/feature_extraction.hpp"
#include "estimation/lidar_odometry/lidar_odometry.hpp"
#include "tests/unit/lidar_odometry_test_scene.hpp"

namespace deckloc::est::lo {
namespace {

constexpr double kLidarHeightM = 2.0;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

LidarOdometryConfig test_config(std::size_t max_points) {
  LidarOdometryConfig c;
  c.max_points = max_points;
  c.max_rings = 64;
  return c;
}

struct PairResult {
  OdometryStep step;
  Eigen::Isometry3d truth;
};

PairResult register_pair(LidarOdometryConfig config) {
  const test::Scene scene = test::rich_scene();
  const test::LidarModel model;
  const Eigen::Isometry3d T0 = test::pose_xyz_yaw(0, 0, kLidarHeightM, 0);
  const Eigen::Isometry3d T1 = test::pose_xyz_yaw(0.30, -0.12, kLidarHeightM + 0.01, 2.0 * kDegToRad);
  const LidarSweep s0 = test::cast_sweep(scene, model, 0.0, test::static_pose(T0));
  const LidarSweep s1 = test::cast_sweep(scene, model, 0.1, test::static_pose(T1));
  config.deskew = false;  // both sweeps were taken standing still
  LidarOdometry lo(config);
  lo.process(s0);
  return {lo.process(s1), T0.inverse() * T1};
}

// With planar features only, every residual of eq. 15 vanishes at the true motion (the scene's
// faces are exact planes), so the minimum of eq. 16 is the truth: recovered to < 1 mm / 0.01 deg.
TEST(LidarOdometryRegistration, RecoversAKnownRigidMotionFromPlanes) {
  LidarOdometryConfig config = test_config(40000);
  config.features.edges_per_sector = 0;
  const PairResult r = register_pair(config);
  ASSERT_TRUE(r.step.has_motion);
  ASSERT_TRUE(r.step.scan_result.ok()) << to_string(r.step.scan_result.status);
  ASSERT_EQ(r.step.scan_result.degeneracy.degenerate_directions, 0);
  const Eigen::Isometry3d scan_error = r.truth.inverse() * r.step.scan_motion;
  EXPECT_LT(scan_error.translation().norm(), 1e-3) << "scan-to-scan";
  EXPECT_LT(test::rotation_deg(scan_error), 0.01) << "scan-to-scan";
  EXPECT_GT(r.step.scan_result.planes, 200u);
}

// The default configuration, edges included. A 1-degree lidar samples a corner up to one column
// spacing away from the true edge, differently in each sweep, so edge residuals are biased by
// centimetres (with the default edge weight 1: ~7 mm / 0.08 deg scan-to-scan, ~5 mm / 0.11 deg
// scan-to-map here); the bounds below are those measured with a margin, not the < 1 mm of the
// planar case.
TEST(LidarOdometryRegistration, RecoversAKnownRigidMotionWithEdges) {
  const PairResult r = register_pair(test_config(40000));
  ASSERT_TRUE(r.step.scan_result.ok()) << to_string(r.step.scan_result.status);
  ASSERT_TRUE(r.step.map_refined) << to_string(r.step.map_result.status);
  EXPECT_GT(r.step.scan_result.lines, 50u);
  const Eigen::Isometry3d scan_error = r.truth.inverse() * r.step.scan_motion;
  EXPECT_LT(scan_error.translation().norm(), 0.012) << "scan-to-scan";
  EXPECT_LT(test::rotation_deg(scan_error), 0.12) << "scan-to-scan";
  const Eigen::Isometry3d map_error = r.truth.inverse() * r.step.T_map_lidar;
  EXPECT_LT(map_error.translation().norm(), 0.01) << "scan-to-map";
  EXPECT_LT(test::rotation_deg(map_error), 0.15) << "scan-to-map";
  EXPECT_EQ(r.step.health.state, HealthState::kOk);
  // The covariance is a proper one: symmetric, positive, small in a well-constrained scene.
  EXPECT_TRUE(r.step.map_covariance.isApprox(r.step.map_covariance.transpose(), 1e-9));
  EXPECT_GT(r.step.map_covariance.diagonal().minCoeff(), 0.0);
  EXPECT_LT(r.step.map_covariance.diagonal().maxCoeff(), 1e-3);
}

TEST(LidarOdometryRegistration, DeskewRecoversTheStaticSweep) {
  const test::Scene scene = test::rich_scene();
  const test::LidarModel model;
  const Eigen::Isometry3d T0 = test::pose_xyz_yaw(0, 0, kLidarHeightM, 0);
  // 5 m/s forward and 30 degrees/s of yaw: 0.5 m and 3 degrees over the sweep.
  const test::PoseAt moving = test::moving_pose(T0, 0.0, Eigen::Vector3d(5.0, 0, 0), 30 * kDegToRad);
  const LidarSweep sweep = test::cast_sweep(scene, model, 0.0, moving);
  FeatureExtractor extractor(FeatureConfig{}, 64, sweep.points.size());
  FeatureSet f;
  extractor.extract(sweep.points, f);
  const Eigen::Isometry3d motion = T0.inverse() * moving(model.sweep_s);

  const auto worst_planar_error = [&](const FeatureSet& set) {
    double worst = 0;
    for (const Feature& p : set.plane_targets) worst = std::max(worst, scene.distance(T0 * p.p));
    return worst;
  };
  const double raw_error = worst_planar_error(f);  // p = raw before deskew
  deskew(f, motion, model.sweep_s);
  const double deskewed_error = worst_planar_error(f);
  EXPECT_GT(raw_error, 0.1) << "the sweep was not distorted: the test would prove nothing";
  EXPECT_LT(deskewed_error, 2e-3);
}

TEST(LidarOdometryRegistration, TracksAMovingLidarWithDeskew) {
  const test::Scene scene = test::rich_scene();
  const test::LidarModel model;
  const Eigen::Isometry3d T0 = test::pose_xyz_yaw(0, 0, kLidarHeightM, 0);
  // 8 m/s and 20 degrees/s: 0.8 m and 2 degrees of distortion within each sweep.
  const test::PoseAt moving = test::moving_pose(T0, 0.0, Eigen::Vector3d(8.0, 1.0, 0), 20 * kDegToRad);
  const auto run = [&](bool deskew_on) {
    LidarOdometryConfig config = test_config(40000);
    config.deskew = deskew_on;
    LidarOdometry lo(config);
    Eigen::Isometry3d last = Eigen::Isometry3d::Identity();
    constexpr int kSweeps = 6;
    for (int k = 0; k < kSweeps; ++k) last = lo.process(test::cast_sweep(scene, model, k * model.sweep_s, moving)).T_map_lidar;
    const Eigen::Isometry3d truth = T0.inverse() * moving((kSweeps - 1) * model.sweep_s);
    return (truth.inverse() * last).translation().norm();
  };
  const double with = run(true), without = run(false);
  EXPECT_LT(with, 0.03);  // measured 2.1 cm after 4 m: the edge bias, not the deskew, limits it
  EXPECT_GT(without, 2 * with) << "deskew made no difference";
}

}  // namespace
}  // namespace deckloc::est::lo
