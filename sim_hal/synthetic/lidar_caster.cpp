#include "sim_hal/synthetic/lidar_caster.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace deckloc::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

struct BeamElevation {
  double cos_elevation, sin_elevation;
};

// Beams evenly spaced in elevation, lowest first (ring 0).
std::vector<BeamElevation> beam_elevations(const SpinningLidarModel& model) {
  std::vector<BeamElevation> beams;
  const double span = model.max_elevation_deg - model.min_elevation_deg;
  for (int b = 0; b < model.beams; ++b) {
    const double fraction = model.beams > 1 ? static_cast<double>(b) / (model.beams - 1) : 0.5;
    const double elevation = (model.min_elevation_deg + fraction * span) * kDegToRad;
    beams.push_back({std::cos(elevation), std::sin(elevation)});
  }
  return beams;
}

// One beam: the return it would report, false when it hits nothing within range. `hit` is
// scratch space reused across beams.
bool cast_beam(const SceneView& view, const SyntheticScene& scene, const SpinningLidarModel& model,
               const Eigen::Matrix3d& R_world_lidar, const Eigen::Vector3d& dir_lidar,
               SplitMix64& rng, SyntheticRayHit& hit, hal::LidarPoint& point) {
  if (!view.intersect(R_world_lidar * dir_lidar, model.max_range_m, hit)) return false;
  const double range = hit.distance + model.range_noise_std_m * rng.gaussian();
  if (range < model.min_range_m || range > model.max_range_m) return false;
  const double albedo =
      scene.albedo(hit, TextureFootprint::round(hit.distance * model.beam_divergence_rad));
  point.x = static_cast<float>(range * dir_lidar.x());
  point.y = static_cast<float>(range * dir_lidar.y());
  point.z = static_cast<float>(range * dir_lidar.z());
  point.intensity = static_cast<float>(
      std::clamp(model.intensity_floor + model.intensity_gain * albedo, 0.0, 1.0));
  return true;
}

}  // namespace

int SpinningLidarModel::columns() const {
  return static_cast<int>(std::lround(360.0 / azimuth_step_deg));
}

void cast_lidar_sweep(const SyntheticScene& scene, const SpinningLidarModel& model,
                      const SyntheticTrajectory& trajectory, const Eigen::Isometry3d& T_body_lidar,
                      double sweep_start_s, SplitMix64& rng, hal::LidarScan& out) {
  if (out.capacity() < model.max_points()) {
    throw std::invalid_argument("cast_lidar_sweep: scan capacity below beams x columns");
  }
  out.clear();
  out.stamp = from_seconds(sweep_start_s);
  out.sweep_duration = from_seconds(model.sweep_duration_s);
  const int columns = model.columns();
  const std::vector<BeamElevation> beams = beam_elevations(model);
  SyntheticRayHit hit;
  for (int column = 0; column < columns; ++column) {
    // Column centres: the first is half a step clockwise of the rear, the last half a step short.
    const double fraction = (column + 0.5) / columns;
    const double azimuth = kPi - 2.0 * kPi * fraction;
    const double offset_s = fraction * model.sweep_duration_s;
    const Eigen::Isometry3d T_world_lidar =
        trajectory.T_world_body(sweep_start_s + offset_s) * T_body_lidar;
    const double cos_azimuth = std::cos(azimuth), sin_azimuth = std::sin(azimuth);
    // All beams of a column share its horizontal direction (|elevation| < 90 degrees).
    const SceneView view =
        scene.view_from(T_world_lidar.translation(),
                        T_world_lidar.linear() * Eigen::Vector3d(cos_azimuth, sin_azimuth, 0.0));
    hal::LidarPoint point;
    point.time_offset_s = static_cast<float>(offset_s);
    for (int beam = 0; beam < model.beams; ++beam) {
      const BeamElevation& e = beams[static_cast<std::size_t>(beam)];
      const Eigen::Vector3d dir_lidar(e.cos_elevation * cos_azimuth, e.cos_elevation * sin_azimuth,
                                      e.sin_elevation);
      if (!cast_beam(view, scene, model, T_world_lidar.linear(), dir_lidar, rng, hit, point)) {
        continue;
      }
      point.ring = static_cast<std::uint16_t>(beam);
      out.push_back(point);
    }
  }
}

}  // namespace deckloc::sim
