#pragma once
// The simulated devices behind the HAL interfaces. Each produces its samples on demand, at
// exact multiples of its period, until the scenario's duration.
#include <memory>
#include <string>

#include "hal/devices.hpp"
#include "sim_hal/motion/imu_model.hpp"
#include "sim_hal/sensors/spinning_lidar.hpp"
#include "sim_hal/sensors/stereo_renderer.hpp"
#include "sim_hal/sim_backend/sim_world_state.hpp"

namespace deckloc::sim {

// Streams of per-sample seeds, one per device, so devices never share noise.
enum class SeedStream : std::uint64_t { kCamera = 1, kLidar = 2, kImu = 3 };

class SimStereoCamera final : public hal::StereoCamera {
 public:
  explicit SimStereoCamera(std::shared_ptr<const SimWorldState> state);
  hal::CameraInfo info() const override;
  std::optional<TimeNs> next_sample_time() override;
  const std::string& error() const override { return error_; }
  hal::ReadStatus read(hal::StereoFrame& out) override;

 private:
  std::shared_ptr<const SimWorldState> state_;
  StereoRenderer renderer_;
  std::uint64_t next_frame_ = 0;
  // A frozen camera repeats its last image; it is kept here (allocated once).
  hal::ImageBuffer last_left_, last_right_;
  bool have_last_ = false;
  std::string error_;
};

class SimLidar final : public hal::Lidar {
 public:
  explicit SimLidar(std::shared_ptr<const SimWorldState> state);
  hal::LidarInfo info() const override;
  std::optional<TimeNs> next_sample_time() override;
  std::optional<TimeNs> next_available_time() override;  // the end of the sweep
  const std::string& error() const override { return error_; }
  hal::ReadStatus read(hal::LidarScan& out) override;

 private:
  void skip_dropped_sweeps();
  std::shared_ptr<const SimWorldState> state_;
  SpinningLidar lidar_;
  MaterialTextures textures_;  // the camera's, so intensity and gray level share their patterns
  std::uint64_t next_sweep_ = 0;
  std::string error_;
};

class SimImu final : public hal::Imu {
 public:
  explicit SimImu(std::shared_ptr<const SimWorldState> state);
  std::optional<TimeNs> next_sample_time() override;
  const std::string& error() const override { return error_; }
  hal::ReadStatus read(hal::ImuSample& out) override;

 private:
  std::shared_ptr<const SimWorldState> state_;
  motion::ImuModel model_;
  std::uint64_t next_index_ = 0;
  std::string error_;
};

class SimGroundTruth final : public hal::GroundTruth {
 public:
  explicit SimGroundTruth(std::shared_ptr<const SimWorldState> state);
  std::optional<TimeNs> next_sample_time() override;
  const std::string& error() const override { return error_; }
  hal::ReadStatus read(hal::PoseStamped& out) override;

 private:
  std::shared_ptr<const SimWorldState> state_;
  std::uint64_t next_index_ = 0;
  std::string error_;
};

}  // namespace deckloc::sim
