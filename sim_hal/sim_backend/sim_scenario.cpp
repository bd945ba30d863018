#include "sim_hal/sim_backend/sim_scenario.hpp"

namespace deckloc::sim {
namespace {

// Camera under the nose: 7 m ahead of the body origin (which sits on the deck between the main
// gear), 1.6 m above the deck, optical axis level and forward.
constexpr double kCameraForwardM = 7.0;
constexpr double kCameraHeightM = 1.6;
// Lidar on top of the fuselage, 2 m ahead of the body origin, 3.2 m up.
constexpr double kLidarForwardM = 2.0;
constexpr double kLidarHeightM = 3.2;

Eigen::Isometry3d camera_mount_nominal() {
  // Columns: camera x (right) = -body y, camera y (down) = -body z, camera z (forward) = body x.
  Eigen::Matrix3d R_B_C;
  R_B_C << 0, 0, 1,  //
      -1, 0, 0,      //
      0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_B_C;
  T.translation() = Eigen::Vector3d(kCameraForwardM, 0.0, kCameraHeightM);
  return T;
}

}  // namespace

SimScenario default_sim_scenario(const std::string& scene_file) {
  SimScenario s;
  s.scene_file = scene_file;
  s.trajectory.taxi.waypoints = motion::default_taxi_waypoints();
  s.trajectory.ship.initial_position_W = Eigen::Vector3d(0.0, 0.0, s.deck_height_above_sea_m);
  s.camera_mount.T_B_S_nominal = camera_mount_nominal();
  s.lidar_mount.T_B_S_nominal = Eigen::Isometry3d::Identity();
  s.lidar_mount.T_B_S_nominal.translation() = Eigen::Vector3d(kLidarForwardM, 0.0, kLidarHeightM);
  return s;
}

}  // namespace deckloc::sim
