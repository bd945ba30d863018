#include "firmware_app/service/pipeline.hpp"

#include <stdexcept>
#include <string>

namespace deckloc::app {
namespace {

// One slot being filled by acquisition and one being processed by the consumer.
constexpr int kSlotsOutsideQueue = 2;

void require_pool_fits(int pool, const char* pool_key, int queue, const char* queue_key) {
  if (pool < queue + kSlotsOutsideQueue) {
    throw std::invalid_argument(std::string("capacity.") + pool_key + " = " + std::to_string(pool) +
                                " is too small for capacity." + queue_key + " = " +
                                std::to_string(queue) + " (need at least " +
                                std::to_string(queue + kSlotsOutsideQueue) + ")");
  }
}

TimeNs deadline_of(const ThreadConfig& t, double sample_rate_hz) {
  if (t.deadline_ms > 0) return from_seconds(t.deadline_ms * 1e-3);
  if (t.period_ms > 0) return from_seconds(t.period_ms * 1e-3);
  return sample_rate_hz > 0 ? from_seconds(1.0 / sample_rate_hz) : 0;
}

double input_rate_of(TaskId id, const SensorsConfig& s) {
  switch (id) {
    case TaskId::kVisualOdometry: return s.camera.rate_hz;
    case TaskId::kLidarOdometry:
    case TaskId::kFusion: return s.lidar.rate_hz;
    default: return 0.0;
  }
}

}  // namespace

void check_pool_capacities(const ServiceConfig& cfg) {
  require_pool_fits(cfg.capacity.stereo_frame_pool, "stereo_frame_pool", cfg.capacity.camera_queue,
                    "camera_queue");
  require_pool_fits(cfg.capacity.lidar_scan_pool, "lidar_scan_pool", cfg.capacity.lidar_queue,
                    "lidar_queue");
}

Pipeline::Pipeline(const ServiceConfig& cfg, const hal::RigDescription& rig_at_start, hal::Clock& clk)
    : config(cfg),
      rig(rig_at_start),
      clock(clk),
      lock_step(cfg.loop.mode == LoopMode::kLockStep),
      frame_pool(static_cast<std::size_t>(cfg.capacity.stereo_frame_pool),
                 [&](hal::StereoFrame& f) {
                   const auto pixels = static_cast<std::size_t>(cfg.sensors.camera.max_width) *
                                       static_cast<std::size_t>(cfg.sensors.camera.max_height);
                   f.left = hal::ImageBuffer(pixels);
                   f.right = hal::ImageBuffer(rig_at_start.camera && rig_at_start.camera->has_right ? pixels : 0);
                 }),
      scan_pool(static_cast<std::size_t>(cfg.capacity.lidar_scan_pool),
                [&](hal::LidarScan& s) { s.reserve(static_cast<std::size_t>(cfg.sensors.lidar.max_points)); }),
      camera_queue("camera", static_cast<std::size_t>(cfg.capacity.camera_queue)),
      lidar_queue("lidar", static_cast<std::size_t>(cfg.capacity.lidar_queue)),
      imu_queue("imu", static_cast<std::size_t>(cfg.capacity.imu_queue)),
      fusion_imu_queue("fusion_imu", static_cast<std::size_t>(cfg.capacity.imu_queue)),
      odometry_queue("odometry", static_cast<std::size_t>(cfg.capacity.odometry_queue)),
      output_queue("output", static_cast<std::size_t>(cfg.capacity.output_queue)),
      calibration_queue("calibration", static_cast<std::size_t>(cfg.capacity.calibration_queue)),
      command_queue("commands", kCommandQueueCapacity),
      overlay_snapshot(static_cast<std::size_t>(cfg.sensors.camera.max_width) *
                           static_cast<std::size_t>(cfg.sensors.camera.max_height),
                       static_cast<std::size_t>(cfg.sensors.lidar.max_points),
                       cfg.calibration.write_overlay && cfg.sensors.camera.enabled && cfg.sensors.lidar.enabled &&
                           rig_at_start.camera.has_value() && rig_at_start.lidar.has_value()) {
  const auto& names = task_names();
  for (const ThreadConfig& t : cfg.threads) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == t.name) thread_table[i] = t;
    }
  }
  for (std::size_t i = 0; i < kTaskCount; ++i) {
    const auto id = static_cast<TaskId>(i);
    stats[i] = std::make_unique<TaskStats>(names[i], deadline_of(thread_table[i], input_rate_of(id, cfg.sensors)));
  }
}

}  // namespace deckloc::app
