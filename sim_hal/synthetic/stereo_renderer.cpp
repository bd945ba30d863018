#include "sim_hal/synthetic/stereo_renderer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kMaxGray = 255.0;
// At grazing incidence a pixel's footprint grows without bound; this caps it (the texture has
// long faded to its mean by then). Cosine of the angle between ray and surface normal.
constexpr double kMinIncidenceCos = 0.01;
// Noise comes from a table of Gaussian samples indexed by a fast random integer: a Box-Muller
// per pixel would cost more than the ray cast itself.
constexpr int kNoiseTableBits = 12;

struct Lighting {
  Eigen::Vector3d sun;  // unit, pointing toward the sun
  double ambient;
  double
      inv_ground_shade;  // 1 / shading of an upward face: normalised so the ground shows its albedo
};

Lighting make_lighting(const RenderOptions& options) {
  const double el = options.sun_elevation_deg * kDegToRad;
  const double az = options.sun_azimuth_deg * kDegToRad;
  Lighting light;
  light.sun =
      Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  light.ambient = options.ambient;
  light.inv_ground_shade =
      1.0 / (options.ambient + (1.0 - options.ambient) * std::max(0.0, light.sun.z()));
  return light;
}

double shade(const Lighting& light, const Eigen::Vector3d& normal) {
  const double direct = std::max(0.0, normal.dot(light.sun));
  return (light.ambient + (1.0 - light.ambient) * direct) * light.inv_ground_shade;
}

// The patch of surface one pixel covers, by ray differentials (Igehy 1999): how the hit point
// moves when the ray moves by one pixel in x (step_x) or y (step_y). With the hit at
// P = o + s ray on a plane with normal n, a ray change dD moves it by
//   dP = s (dD - ray (n . dD) / (n . ray)),
// which grows without bound at grazing incidence; n . ray is held at kMinIncidenceCos |ray|.
// (Divisions are done once as reciprocals: this runs for every pixel.)
TextureFootprint pixel_footprint(const SyntheticRayHit& hit, const Eigen::Vector3d& ray, double ray_norm,
                                 double inv_ray_norm, const Eigen::Vector3d& step_x,
                                 const Eigen::Vector3d& step_y) {
  const double s = hit.distance * inv_ray_norm;
  const double min_n_ray = kMinIncidenceCos * ray_norm;
  double n_ray = hit.normal.dot(ray);
  if (std::abs(n_ray) < min_n_ray) n_ray = std::copysign(min_n_ray, n_ray);
  const double inv_n_ray = 1.0 / n_ray;
  const Eigen::Vector3d dPx = s * (step_x - ray * (hit.normal.dot(step_x) * inv_n_ray));
  const Eigen::Vector3d dPy = s * (step_y - ray * (hit.normal.dot(step_y) * inv_n_ray));
  TextureFootprint footprint;
  footprint.isotropic_m = std::sqrt(std::max(dPx.squaredNorm(), dPy.squaredNorm()));
  footprint.along_u_m = std::abs(hit.u_axis.dot(dPx)) + std::abs(hit.u_axis.dot(dPy));
  footprint.along_v_m = std::abs(hit.v_axis.dot(dPx)) + std::abs(hit.v_axis.dot(dPy));
  return footprint;
}

std::array<float, 1u << kNoiseTableBits> make_noise_table(SplitMix64& rng, double std_gray) {
  std::array<float, 1u << kNoiseTableBits> table{};
  for (float& v : table) v = static_cast<float>(std_gray * rng.gaussian());
  return table;
}

}  // namespace

void render_gray_image(const SyntheticScene& scene, const PinholeCamera& camera,
                       const Eigen::Isometry3d& T_world_camera, const RenderOptions& options,
                       std::uint64_t noise_seed, hal::ImageBuffer& out) {
  if (!out.resize(camera.width, camera.height)) {
    throw std::invalid_argument("render_gray_image: buffer too small for the image size");
  }
  const Lighting light = make_lighting(options);
  SplitMix64 rng(noise_seed);
  const auto noise = make_noise_table(rng, options.noise_std_gray);
  // Every pixel ray points into the half-space ahead of the optical axis.
  SceneView view = scene.view_from(T_world_camera.translation(),
                                   Eigen::Vector3d(T_world_camera.linear().col(2)));
  // The unnormalised ray R (x', y', 1) with x' = (x - cx) / fx is linear in x along a row.
  const Eigen::Matrix3d& R = T_world_camera.linear();
  const Eigen::Vector3d step_x = R.col(0) / camera.fx;
  const Eigen::Vector3d step_y = R.col(1) / camera.fy;
  SyntheticRayHit hit;
  for (int y = 0; y < camera.height; ++y) {
    std::uint8_t* row = out.row(y);
    const Eigen::Vector3d row_start =
        R * Eigen::Vector3d(-camera.cx / camera.fx, (y - camera.cy) / camera.fy, 1.0);
    view.restrict_to_plane(row_start.cross(step_x).normalized());  // the row's rays share a plane
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector3d ray = row_start + x * step_x;
      const double ray_norm = ray.norm();
      const double inv_ray_norm = 1.0 / ray_norm;
      const Eigen::Vector3d dir = ray * inv_ray_norm;
      double gray = options.sky_gray;
      if (view.intersect(dir, options.max_distance_m, hit)) {
        const TextureFootprint footprint =
            pixel_footprint(hit, ray, ray_norm, inv_ray_norm, step_x, step_y);
        gray = kMaxGray * scene.albedo(hit, footprint) * shade(light, hit.normal);
      }
      gray += noise[rng.next() >> (64 - kNoiseTableBits)];
      row[x] = static_cast<std::uint8_t>(std::clamp(gray, 0.0, kMaxGray) + 0.5);
    }
  }
}

}  // namespace deckloc::sim
