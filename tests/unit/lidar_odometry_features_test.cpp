// Features on synthetic planes and edges land in the right set (eq. 13 with its guards).
#include <gtest/gtest.h>

#include "estimation/lidar_odometry/feature_extraction.hpp"
#include "tests/unit/lidar_odometry_test_scene.hpp"

namespace deckloc::est::lo {
namespace {

constexpr double kLidarHeightM = 2.0;

TEST(LidarOdometryFeatures, EdgesOnBoxCornersPlanesOnFaces) {
  const test::Scene scene = test::rich_scene();
  const Eigen::Isometry3d T = test::pose_xyz_yaw(0, 0, kLidarHeightM, 0);
  const LidarSweep sweep = test::cast_sweep(scene, test::LidarModel{}, 0.0, test::static_pose(T));
  FeatureConfig config;
  FeatureExtractor extractor(config, 64, sweep.points.size());
  FeatureSet f;
  extractor.extract(sweep.points, f);

  ASSERT_GT(f.edges.size(), 20u);
  ASSERT_GT(f.planes.size(), 200u);
  // An edge point of a 1-degree lidar is within a few column spacings (~r * 0.017) of a box edge.
  int edges_on_corners = 0;
  for (const Feature& e : f.edges) {
    const Eigen::Vector3d w = T * e.p;
    if (scene.distance_to_box_edge(w) < 0.05 * e.p.norm()) ++edges_on_corners;
  }
  EXPECT_GE(edges_on_corners, static_cast<int>(0.9 * static_cast<double>(f.edges.size())));
  for (const Feature& p : f.planes) {
    const Eigen::Vector3d w = T * p.p;
    EXPECT_LT(scene.distance(w), 1e-3);                           // on a surface
    // Smoothness is measured along the ring, which crosses the vertical box edges (the horizontal
    // ones run along it): a planar point on a box face keeps away from the vertical edges.
    if (w.z() > 0.05) {
      EXPECT_GT(scene.distance_to_vertical_edge(w), 0.1) << "planar point on a box corner";
    }
    EXPECT_LT(p.smoothness, config.planar_threshold);
  }
  // Features spread over sectors: no ring gives more than its sector quota.
  std::vector<int> per_ring(64, 0);
  for (const Feature& p : f.planes) ++per_ring[p.ring];
  for (int n : per_ring) EXPECT_LE(n, config.sectors * config.planes_per_sector);
}

TEST(LidarOdometryFeatures, FlatFloorGivesNoEdges) {
  test::Scene scene;  // the floor alone
  const LidarSweep sweep = test::cast_sweep(scene, test::LidarModel{}, 0.0,
                                            test::static_pose(test::pose_xyz_yaw(0, 0, kLidarHeightM, 0)));
  FeatureExtractor extractor(FeatureConfig{}, 64, sweep.points.size());
  FeatureSet f;
  extractor.extract(sweep.points, f);
  EXPECT_TRUE(f.edges.empty());
  EXPECT_GT(f.planes.size(), 100u);
}

TEST(LidarOdometryFeatures, OccludedSideOfARangeJumpIsNotAFeature) {
  // A thin box in front of a far wall: the wall points just beside the box silhouette lie on a
  // shadow boundary and must not be taken as edges.
  test::Scene scene;
  scene.floor = false;
  scene.walls_y = {30.0};
  scene.boxes.push_back({{-0.5, 5, -5}, {0.5, 6, 5}});
  const LidarSweep sweep = test::cast_sweep(scene, test::LidarModel{}, 0.0,
                                            test::static_pose(test::pose_xyz_yaw(0, 0, 0, 0)));
  FeatureExtractor extractor(FeatureConfig{}, 64, sweep.points.size());
  FeatureSet f;
  extractor.extract(sweep.points, f);
  int on_box = 0;
  for (const Feature& e : f.edges) {
    EXPECT_LT(e.p.y(), 10.0) << "an edge on the far wall behind the box silhouette";
    on_box += e.p.y() < 10.0;
  }
  EXPECT_GT(on_box, 0);
}

}  // namespace
}  // namespace deckloc::est::lo
