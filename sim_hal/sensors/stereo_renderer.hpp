#pragma once
// Renders the rectified stereo pair of the simulated deck: radiance by ray casting into a
// DeckWorld (radiance_tracer.hpp), then one exposure for both cameras (they are synchronised and
// share their settings) and each camera's sensor noise (image_sensor.hpp).
//
// Work is split by rows over `threads` std::threads. Noise is seeded per (frame_seed, camera,
// row), so a frame is bit-identical for a seed whatever the thread count.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "hal/image_buffer.hpp"
#include "sim_hal/sensors/image_sensor.hpp"
#include "sim_hal/sensors/material_textures.hpp"
#include "sim_hal/sensors/radiance_tracer.hpp"
#include "sim_hal/sensors/scene_lighting.hpp"
#include "sim_hal/sensors/stereo_camera_model.hpp"
#include "sim_hal/sensors/surface_shader.hpp"
#include "sim_hal/world/deck_world.hpp"

namespace deckloc::sim {

struct StereoRendererConfig {
  int threads = 2;  // the target computer has 2 cores
  RadianceTracerConfig tracer;
  MaterialTextureConfig textures;
  ShadingConfig shading;
  ImageSensorConfig sensor;
};

struct StereoRenderStats {
  TraceStats trace;   // both images
  double gain = 0.0;  // the exposure gain used
};

class StereoRenderer {
 public:
  // Allocates the radiance buffers for the camera's size once.
  explicit StereoRenderer(const StereoCameraModel& camera, const StereoRendererConfig& config = {});

  // Renders the pair seen from T_D_left (left camera's optical frame in D) into `left` and
  // `right`, whose capacity must hold the camera's image; throws std::invalid_argument if not.
  void render(const DeckWorld& world, const SeaSurface& sea, const Eigen::Isometry3d& T_D_left,
              const SceneLighting& lighting, std::uint64_t frame_seed, hal::ImageBuffer& left,
              hal::ImageBuffer& right);

  const StereoRenderStats& last_stats() const { return stats_; }
  const StereoCameraModel& camera() const { return camera_; }

 private:
  StereoCameraModel camera_;
  StereoRendererConfig config_;
  MaterialTextures textures_;
  ImageSensor sensor_;
  std::vector<float> radiance_left_, radiance_right_;
  std::vector<TraceScratch> scratch_;  // one per thread
  std::vector<std::vector<std::uint64_t>> histograms_;  // radiance histogram, one per thread
  StereoRenderStats stats_;
};

}  // namespace deckloc::sim
