#pragma once
// Renders 8-bit gray images of the synthetic scene by casting one ray per pixel through a
// rectified pinhole camera. The gray is the surface albedo under a fixed sun (so box faces differ
// in brightness and edges are visible), the sky a constant, plus a little sensor noise.
#include <Eigen/Geometry>
#include <cstdint>

#include "hal/image_buffer.hpp"
#include "sim_hal/synthetic/synthetic_scene.hpp"

namespace deckloc::sim {

struct PinholeCamera {
  int width = 640, height = 480;
  double fx = 500.0, fy = 500.0;  // pixels
  double cx = 320.0, cy = 240.0;  // pixels; OpenCV convention (pixel centres at integers)
};

struct RenderOptions {
  double sky_gray = 200.0;          // [0, 255]
  double sun_elevation_deg = 55.0;  // above the horizon
  double sun_azimuth_deg = 30.0;    // from world +x toward +y
  double ambient = 0.45;            // [0, 1]; share of light that does not depend on the normal
  double noise_std_gray = 1.0;      // >= 0; Gaussian sensor noise, gray levels
  double max_distance_m = 2000.0;   // rays that hit nothing nearer see the sky
};

// Renders the view from T_world_camera (OpenCV optical frame) into `out`, which must hold
// width x height pixels. The same noise_seed gives the same image. Throws if `out` is too small.
void render_gray_image(const SyntheticScene& scene, const PinholeCamera& camera,
                       const Eigen::Isometry3d& T_world_camera, const RenderOptions& options,
                       std::uint64_t noise_seed, hal::ImageBuffer& out);

}  // namespace deckloc::sim
