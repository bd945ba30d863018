#pragma once
// Radiance seen along one camera ray: Lambertian surfaces under sun, sky and deck lights, a
// Blinn-Phong highlight for specular materials, the sky gradient, fog/haze and lens glare.
//
//   surface = albedo (ambient + sun max(0, n.l) + sum_k I_k max(0, n.l_k) / r_k^2)
//           + specular_gain specular sun max(0, n.h)^exponent
//   seen    = surface t + fog (1 - t) + veil(angle to sun),   t = exp(-extinction range)
#include <array>
#include <vector>

#include <Eigen/Core>

#include "sim_hal/sensors/scene_lighting.hpp"
#include "sim_hal/synthetic/simd_lanes.hpp"

namespace deckloc::sim {

struct ShadingConfig {
  double specular_exponent = 60.0;  // Blinn-Phong: a wet deck's highlight spans a few degrees
};

class SurfaceShader {
 public:
  SurfaceShader(const SceneLighting& lighting, const ShadingConfig& config);

  // Radiance leaving a surface point toward the camera; `ray` is the unit ray from the camera.
  double surface(double albedo, float specular, const Eigen::Vector3d& point_D,
                 const Eigen::Vector3d& normal_D, const Eigen::Vector3d& ray) const;
  // What the camera sees of `radiance` at `range` along `ray`, after air and lens.
  double through_air(double radiance, double range_m, const Eigen::Vector3d& ray) const;
  // A ray that hits nothing.
  double sky(const Eigen::Vector3d& ray) const;

  // through_air(surface(...)) at up to simd::kLanes points of one plane (a renderer's row of a
  // planar block), lane k seen along the unit ray dir[k] at range[k]: the same value per lane as
  // those two calls, with what depends on the normal alone computed once and the rest in SIMD
  // lanes. Writes out[0, count).
  void seen_on_plane(const simd::Double4& albedo, float specular, const simd::Vec3Lanes& point,
                     const Eigen::Vector3d& normal_D, const simd::Vec3Lanes& dir,
                     const simd::Double4& range_m, int count, float* out) const;

 private:
  double veil(const Eigen::Vector3d& ray) const;
  double highlight(double n_half) const;  // n_half^specular_exponent

  Illumination light_;
  std::vector<DeckLight> deck_lights_;
  ShadingConfig config_;
  double veil_inv_two_width_sq_;  // 1 / (2 w^2)
  double veil_cutoff_cos_;        // beyond this angle the veil is negligible
  double sky_transmittance_;      // of the air path the sky is seen through (same for every ray)
  int integer_exponent_ = -1;     // specular_exponent when it is a small whole number, else -1
};

}  // namespace deckloc::sim
