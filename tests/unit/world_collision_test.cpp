// The hull box collides with the objects of the repo's busy deck exactly where they stand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim_hal/world/deck_world.hpp"
#include "sim_hal/world/path_clearance.hpp"

namespace deckloc::sim {
namespace {

const std::string kBusyScene = std::string(DECKLOC_SOURCE_DIR) + "/config/scenes/carrier_deck.yaml";

Eigen::Isometry3d pose_at(double x, double y, double yaw_deg = 0.0) {
  Eigen::Isometry3d T_D_B = Eigen::Isometry3d::Identity();
  T_D_B.translation() = Eigen::Vector3d(x, y, 0.0);
  T_D_B.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T_D_B;
}

class WorldCollision : public ::testing::Test {
 protected:
  void SetUp() override { world_ = DeckWorld::load(kBusyScene); }
  std::unique_ptr<DeckWorld> world_;
  HullBox hull_;
};

TEST_F(WorldCollision, HullOnACrateNamesTheCrate) {
  EXPECT_EQ(world_->first_collision({pose_at(-150.0, 15.0)}, hull_), "crate_8");
}

TEST_F(WorldCollision, HullOnOpenDeckTouchesNothing) {
  EXPECT_EQ(world_->first_collision({pose_at(-50.0, -10.0)}, hull_), "");
  EXPECT_EQ(check_path_clear(*world_, {pose_at(-50.0, -10.0), pose_at(-45.0, -10.0)}, hull_), "");
}

TEST_F(WorldCollision, PathReportsTheFirstObjectAlongIt) {
  std::vector<Eigen::Isometry3d> path;
  for (double x = -80.0; x <= -20.0; x += 1.0) path.push_back(pose_at(x, 10.0));
  EXPECT_EQ(check_path_clear(*world_, path, hull_), "crate_1");
}

TEST_F(WorldCollision, YawedHullIsCheckedAsABoxNotItsBoundingBox) {
  // Yawed 45 deg with the crate ahead of its nose corner: the hull's axis-aligned bounds cover
  // the crate, the hull itself clears it by ~2.5 m...
  const double diagonal = 1.0 / std::sqrt(2.0);
  const double clear_m = 11.3;
  EXPECT_EQ(world_->first_collision({pose_at(-150.0 + clear_m * diagonal, 15.0 + clear_m * diagonal, 45.0)}, hull_),
            "");
  // ...and touches it once moved 3 m closer along its axis.
  const double touching_m = 8.3;
  EXPECT_EQ(world_->first_collision(
                {pose_at(-150.0 + touching_m * diagonal, 15.0 + touching_m * diagonal, 45.0)}, hull_),
            "crate_8");
}

TEST_F(WorldCollision, HullTaxiingIntoTheIslandNamesIt) {
  EXPECT_EQ(world_->first_collision({pose_at(22.0, -15.0)}, hull_), "island");
}

}  // namespace
}  // namespace deckloc::sim
