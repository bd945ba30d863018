#include "firmware_app/service/backend_factory.hpp"

#include <stdexcept>

#include "firmware_app/config/transform_config.hpp"
#include "sim_hal/replay/kitti_replay_backend.hpp"
#include "sim_hal/replay/pose_conversions.hpp"
#include "sim_hal/sim_backend/sim_backend.hpp"

namespace deckloc::app {
namespace {

// The config reader has made a relative scene_file relative to the file that named it.
std::string scene_file_or_default(const std::string& path) {
  return path.empty() ? std::string(DECKLOC_SOURCE_DIR) + "/config/scenes/carrier_deck.yaml" : path;
}

sim::motion::SeaState sea_state_of(SeaStateKind k) {
  switch (k) {
    case SeaStateKind::kCalm: return sim::motion::calm_sea_state();
    case SeaStateKind::kModerate: return sim::motion::moderate_sea_state();
    case SeaStateKind::kRough: return sim::motion::rough_sea_state();
  }
  return sim::motion::moderate_sea_state();
}

sim::LightingCondition lighting_of(LightingKind k) {
  switch (k) {
    case LightingKind::kDay: return sim::LightingCondition::kDay;
    case LightingKind::kDusk: return sim::LightingCondition::kDusk;
    case LightingKind::kNight: return sim::LightingCondition::kNight;
    case LightingKind::kFog: return sim::LightingCondition::kFog;
    case LightingKind::kGlare: return sim::LightingCondition::kGlare;
  }
  return sim::LightingCondition::kDay;
}

}  // namespace

// The config's sim section and sensor mounts as a simulator scenario. The mounts in the config
// are the installation's nominal ones; the simulator adds vibration and shifts on top.
sim::SimScenario sim_scenario_of(const ServiceConfig& cfg) {
  sim::SimScenario s =
      sim::default_sim_scenario(scene_file_or_default(cfg.sim.scene_file));
  s.name = cfg.sim.scenario_name;
  s.seed = static_cast<std::uint64_t>(cfg.sim.seed);
  s.duration_s = cfg.sim.duration_s;
  s.trajectory.ship.sea = sea_state_of(cfg.sim.sea_state);
  s.trajectory.shake.shake_scale = cfg.sim.shake_scale;
  s.trajectory.shake.seed = s.seed;
  s.lighting.condition = lighting_of(cfg.sim.lighting);
  if (!cfg.sim.route.empty()) {
    s.trajectory.taxi.waypoints.clear();
    for (const auto& w : cfg.sim.route) {
      s.trajectory.taxi.waypoints.push_back({Eigen::Vector2d(w[0], w[1]), w[2]});
    }
  }
  s.camera = s.camera.scaled(cfg.sim.camera_scale);
  s.camera.rate_hz = cfg.sensors.camera.rate_hz;
  s.lidar.rate_hz = cfg.sensors.lidar.rate_hz;
  s.lidar.min_range_m = cfg.sensors.lidar.min_range_m;
  s.lidar.max_range_m = cfg.sensors.lidar.max_range_m;
  s.imu.rate_hz = cfg.sensors.imu.rate_hz;
  s.imu.seed = s.seed;
  for (const SimFaultConfig& f : cfg.sim.faults) {
    sim::SimFault fault;
    fault.kind = f.kind == SimFaultKindConfig::kLidarDropout   ? sim::SimFaultKind::kLidarDropout
                 : f.kind == SimFaultKindConfig::kCameraFreeze ? sim::SimFaultKind::kCameraFreeze
                                                               : sim::SimFaultKind::kLightingChange;
    fault.start_s = f.start_s;
    fault.duration_s = f.duration_s;
    fault.lighting = lighting_of(f.lighting);
    s.faults.push_back(fault);
  }
  for (const MountShiftConfig& m : cfg.sim.mount_shifts) {
    sim::motion::MountShift shift;
    shift.start_time_s = m.start_s;
    shift.ramp_duration_s = m.ramp_s;
    shift.translation_m = Eigen::Vector3d(m.step.xyz_m[0], m.step.xyz_m[1], m.step.xyz_m[2]);
    shift.rotation_deg = Eigen::Vector3d(m.step.rpy_deg[0], m.step.rpy_deg[1], m.step.rpy_deg[2]);
    (m.sensor == MountedSensor::kCamera ? s.camera_mount : s.lidar_mount).shifts.push_back(shift);
  }
  s.camera_mount.T_B_S_nominal = sim::isometry_from_pose(to_pose(cfg.sensors.camera.T_body_camera));
  s.lidar_mount.T_B_S_nominal = sim::isometry_from_pose(to_pose(cfg.sensors.lidar.T_body_lidar));
  s.T_body_imu = sim::isometry_from_pose(to_pose(cfg.sensors.imu.T_body_imu));
  return s;
}

std::unique_ptr<hal::Backend> open_backend(const ServiceConfig& cfg) {
  switch (cfg.backend) {
    case BackendKind::kReplay: {
      sim::KittiReplayOptions o;
      o.sequence_dir = cfg.replay.sequence_dir;
      o.ground_truth_file = cfg.replay.ground_truth_file;
      o.use_camera = cfg.sensors.camera.enabled;
      o.use_lidar = cfg.sensors.lidar.enabled;
      o.T_body_camera = to_pose(cfg.sensors.camera.T_body_camera);
      o.lidar_sweep_duration_s = 1.0 / cfg.sensors.lidar.rate_hz;
      o.lidar_min_range_m = cfg.sensors.lidar.min_range_m;
      o.lidar_max_range_m = cfg.sensors.lidar.max_range_m;
      o.lidar_beams = cfg.sensors.lidar.beams;
      o.use_imu = cfg.sensors.imu.enabled;
      return sim::KittiReplayBackend::open(o);
    }
    case BackendKind::kSim:
      return sim::SimBackend::open(sim_scenario_of(cfg));
    case BackendKind::kHardware:
      throw std::runtime_error(
          "backend 'hardware': the camera and lidar drivers are not built yet; use backend: replay");
  }
  throw std::runtime_error("unknown backend");
}

}  // namespace deckloc::app
