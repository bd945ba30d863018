#include "firmware_app/service/backend_factory.hpp"

#include <stdexcept>

#include "firmware_app/config/transform_config.hpp"
#include "sim_hal/replay/kitti_replay_backend.hpp"

namespace deckloc::app {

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
      return sim::KittiReplayBackend::open(o);
    }
    case BackendKind::kSim:
      throw std::runtime_error(
          "backend 'sim': the deck simulator is not built yet; use backend: replay (config/kitti.yaml)");
    case BackendKind::kHardware:
      throw std::runtime_error(
          "backend 'hardware': the camera and lidar drivers are not built yet; use backend: replay");
  }
  throw std::runtime_error("unknown backend");
}

}  // namespace deckloc::app
