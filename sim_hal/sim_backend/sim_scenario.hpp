#pragma once
// Everything that defines one simulated run: the world, the motion of ship and aircraft, the
// sensor models and mounts, the lighting, and the faults. A run is a deterministic function of
// this and its seed. The service fills it from the config's `sim:` section.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sim_hal/motion/aircraft_trajectory.hpp"
#include "sim_hal/motion/imu_model.hpp"
#include "sim_hal/motion/sensor_mount.hpp"
#include "sim_hal/sensors/scene_lighting.hpp"
#include "sim_hal/sensors/spinning_lidar.hpp"
#include "sim_hal/sensors/stereo_camera_model.hpp"
#include "sim_hal/world/deck_world.hpp"

namespace deckloc::sim {

enum class SimFaultKind : std::uint8_t {
  kLidarDropout,    // no scans at all during the interval
  kCameraFreeze,    // the last frame is delivered again, with new timestamps
  kLightingChange,  // the scene's lighting switches to `lighting` (night, fog, glare)
};

struct SimFault {
  SimFaultKind kind = SimFaultKind::kLidarDropout;
  double start_s = 0.0;
  double duration_s = 0.0;
  LightingCondition lighting = LightingCondition::kNight;  // kLightingChange only

  bool active_at(double t) const { return t >= start_s && t < start_s + duration_s; }
};

struct SimScenario {
  std::string name = "nominal";
  std::string scene_file;           // required: config/scenes/*.yaml
  std::uint64_t seed = 1;
  double duration_s = 0.0;          // 0 = the taxi path's own duration
  // The flight deck stands this high above the mean water surface (a carrier's is ~18 m).
  double deck_height_above_sea_m = 18.0;

  motion::AircraftTrajectoryConfig trajectory;
  // Nominal mounts in the body frame; shifts and vibration are in the mount configs.
  motion::SensorMountConfig camera_mount;  // T_B_camera (left camera, optical frame)
  motion::SensorMountConfig lidar_mount;   // T_B_lidar
  HullBox hull;

  StereoCameraModel camera;
  SceneLighting lighting;
  SpinningLidarConfig lidar;
  motion::ImuConfig imu;
  // The IMU's rigid mount: its samples are the specific force of this point and the rate, in
  // these axes (no vibration model: IMUs sit on isolators tuned below the airframe's shake).
  Eigen::Isometry3d T_body_imu = Eigen::Isometry3d::Identity();
  double ground_truth_rate_hz = 100.0;

  std::vector<SimFault> faults;
};

// The paper's rig (§5): stereo camera under the nose looking forward, lidar on top of the
// fuselage; mounts as a real installation would have them (documented in the .cpp).
SimScenario default_sim_scenario(const std::string& scene_file);

}  // namespace deckloc::sim
