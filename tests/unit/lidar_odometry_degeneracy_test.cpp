// Degeneracy: a pure plane and a corridor are reported degenerate along the right axes, the
// degenerate directions keep their prediction (solution remapping), a rich scene is not degenerate.
#include <gtest/gtest.h>

#include "estimation/lidar_odometry/degeneracy.hpp"
#include "estimation/lidar_odometry/lidar_odometry.hpp"
#include "tests/unit/lidar_odometry_test_scene.hpp"

namespace deckloc::est::lo {
namespace {

constexpr double kLidarHeightM = 2.0;

TEST(LidarOdometryDegeneracy, EigenAnalysisFindsTheWeakAxis) {
  const double lever = DegeneracyConfig{}.rotation_lever_m;
  Matrix6d H = Matrix6d::Identity() * 1000.0;
  H.bottomRightCorner<3, 3>() *= lever * lever;  // rotation information scales with the lever arm
  H(1, 1) = 1.0;  // y translation barely constrained
  const DegeneracyReport r = analyse_degeneracy(H, DegeneracyConfig{});
  EXPECT_EQ(r.degenerate_directions, 1);
  EXPECT_EQ(r.weakest_axis, Axis::kY);
  Vector6d delta;
  delta << 1, 2, 3, 0.1, 0.2, 0.3;
  const Vector6d remapped = r.projection * delta;
  EXPECT_NEAR(remapped(1), 0.0, 1e-9);  // the degenerate direction is not updated
  EXPECT_NEAR(remapped(0), 1.0, 1e-9);
  EXPECT_NEAR(remapped(5), 0.3, 1e-9);
  const Matrix6d cov = covariance_from_information(H, 1e-4, DegeneracyConfig{});
  EXPECT_NEAR(cov(1, 1), DegeneracyConfig{}.degenerate_variance, 1e-6);
  EXPECT_NEAR(cov(0, 0), 1e-7, 1e-12);
  EXPECT_NEAR(cov(5, 5), 1e-4 / (1000.0 * lever * lever), 1e-12);
}

// Two sweeps from poses `a` and `b` in `scene`; returns the second step.
OdometryStep run_pair(const test::Scene& scene, const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const test::LidarModel model;
  LidarOdometryConfig config;
  config.max_points = 40000;
  config.max_rings = 64;
  config.deskew = false;
  LidarOdometry lo(config);
  lo.process(test::cast_sweep(scene, model, 0.0, test::static_pose(a)));
  return lo.process(test::cast_sweep(scene, model, 0.1, test::static_pose(b)));
}

TEST(LidarOdometryDegeneracy, PurePlaneLeavesThreeDirectionsFree) {
  test::Scene plane;  // floor only: x, y and yaw unobservable
  const OdometryStep s = run_pair(plane, test::pose_xyz_yaw(0, 0, kLidarHeightM, 0),
                                  test::pose_xyz_yaw(0.5, 0, kLidarHeightM, 0));
  ASSERT_EQ(s.health.state, HealthState::kDegenerate) << to_string(s.health.state);
  EXPECT_EQ(s.scan_result.degeneracy.degenerate_directions, 3);
  const Axis a = s.health.axis;
  EXPECT_TRUE(a == Axis::kX || a == Axis::kY || a == Axis::kYaw) << to_string(a);
  // Remapping: the unobservable forward motion is the prediction (zero: no velocity yet), not noise.
  EXPECT_NEAR(s.scan_motion.translation().x(), 0.0, 1e-9);
  EXPECT_NEAR(s.scan_motion.translation().z(), 0.0, 1e-3);  // observable: no height change
}

TEST(LidarOdometryDegeneracy, CorridorIsDegenerateAlongItsAxis) {
  test::Scene corridor;  // floor and two walls along x
  corridor.walls_y = {-4.0, 4.0};
  const OdometryStep s = run_pair(corridor, test::pose_xyz_yaw(0, 0, kLidarHeightM, 0),
                                  test::pose_xyz_yaw(0.4, 0.1, kLidarHeightM, 0.01));
  ASSERT_EQ(s.health.state, HealthState::kDegenerate);
  EXPECT_EQ(s.scan_result.degeneracy.degenerate_directions, 1);
  EXPECT_EQ(s.health.axis, Axis::kX);
  // The constrained directions are still solved: y and yaw.
  EXPECT_NEAR(s.scan_motion.translation().y(), 0.1, 2e-3);
  EXPECT_NEAR(s.T_map_lidar.translation().y(), 0.1, 2e-3);
}

TEST(LidarOdometryDegeneracy, RichSceneIsNotDegenerate) {
  const OdometryStep s = run_pair(test::rich_scene(), test::pose_xyz_yaw(0, 0, kLidarHeightM, 0),
                                  test::pose_xyz_yaw(0.4, 0.1, kLidarHeightM, 0.01));
  EXPECT_EQ(s.health.state, HealthState::kOk);
  EXPECT_EQ(s.scan_result.degeneracy.degenerate_directions, 0);
  EXPECT_GT(s.scan_result.degeneracy.eigenvalues(0), DegeneracyConfig{}.min_eigenvalue);
}

}  // namespace
}  // namespace deckloc::est::lo
