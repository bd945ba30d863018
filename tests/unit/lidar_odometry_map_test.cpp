// The local map stays within the capacity fixed at construction however long the run.
#include <gtest/gtest.h>

#include "estimation/lidar_odometry/lidar_odometry.hpp"
#include "estimation/lidar_odometry/local_map.hpp"
#include "tests/unit/lidar_odometry_test_scene.hpp"

namespace deckloc::est::lo {
namespace {

TEST(LidarOdometryMap, CapacityNeverExceeded) {
  LocalMapConfig config;
  config.keyframes = 4;
  config.max_points_per_keyframe = 500;
  config.voxel_size_m = 0.1;
  LocalMap map(config);
  const std::size_t capacity = map.point_capacity();
  FeatureSet f;
  for (int i = 0; i < 3000; ++i) {  // far more points than a keyframe may keep
    Feature e;
    e.p = Eigen::Vector3d(0.05 * i, 0.3 * (i % 7), 0.2 * (i % 11));
    f.edge_targets.push_back(e);
    f.plane_targets.push_back(e);
    f.paint_targets.push_back(e);
  }
  std::size_t most = 0;
  for (int k = 0; k < 200; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation().x() = 2.0 * k;
    ASSERT_TRUE(map.wants_keyframe(T));
    map.insert(f, T);
    ASSERT_LE(map.keyframes(), config.keyframes);
    const std::size_t points = map.edge_points() + map.plane_points() + map.paint_points();
    ASSERT_LE(points, capacity);
    ASSERT_EQ(map.point_capacity(), capacity);
    most = std::max(most, points);
  }
  EXPECT_EQ(most, capacity);  // the cap binds: the test did fill the map
}

TEST(LidarOdometryMap, LongRunKeepsTheMapBounded) {
  const test::Scene scene = test::rich_scene();
  const test::LidarModel model;
  LidarOdometryConfig config;
  config.max_points = 40000;
  config.max_rings = 64;
  config.map.keyframes = 3;
  LidarOdometry lo(config);
  const test::PoseAt moving = test::moving_pose(test::pose_xyz_yaw(-6, 0, 2, 0), 0, Eigen::Vector3d(6, 0, 0), 0);
  std::size_t keyframes_seen = 0;
  for (int k = 0; k < 20; ++k) {
    lo.process(test::cast_sweep(scene, model, k * model.sweep_s, moving));
    keyframes_seen = std::max(keyframes_seen, lo.map().keyframes());
    ASSERT_LE(lo.map().keyframes(), config.map.keyframes);
    ASSERT_LE(lo.map().edge_points() + lo.map().plane_points(), lo.map().point_capacity());
  }
  EXPECT_EQ(keyframes_seen, config.map.keyframes);
}

}  // namespace
}  // namespace deckloc::est::lo
