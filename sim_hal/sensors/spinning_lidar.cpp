#include "sim_hal/sensors/spinning_lidar.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kFullTurnDeg = 360.0;
// A footprint at grazing incidence is capped at this cosine (~87 degrees): beyond it the beam's
// patch would stretch without bound over a surface it barely lights.
constexpr double kMinFootprintCosine = 0.05;
}  // namespace

int SpinningLidarConfig::columns() const {
  return static_cast<int>(std::lround(kFullTurnDeg / azimuth_step_deg));
}

double SpinningLidarConfig::beam_elevation_rad(int ring) const {
  const double fraction = beams > 1 ? static_cast<double>(ring) / (beams - 1) : 0.5;
  return (min_elevation_deg + fraction * (max_elevation_deg - min_elevation_deg)) * kDegToRad;
}

double SpinningLidarConfig::column_azimuth_rad(int column, double phase) const {
  return kPi - 2.0 * kPi * (column + phase) / columns();
}

double SpinningLidarConfig::column_time_offset_s(int column, double phase) const {
  return (column + phase) / columns() * sweep_duration_s();
}

void SpinningLidarConfig::validate() const {
  auto require = [](bool ok, const char* field) {
    if (!ok) throw std::invalid_argument(std::string("SpinningLidarConfig: bad ") + field);
  };
  require(beams >= 1, "beams");
  require(max_elevation_deg >= min_elevation_deg, "max_elevation_deg");
  require(azimuth_step_deg > 0.0 && azimuth_step_deg <= kFullTurnDeg, "azimuth_step_deg");
  require(rate_hz > 0.0, "rate_hz");
  require(min_range_m >= 0.0 && max_range_m > min_range_m, "max_range_m");
  require(range_noise_std_m >= 0.0, "range_noise_std_m");
  require(detection_reference_range_m > 0.0, "detection_reference_range_m");
  require(detection_threshold > 0.0, "detection_threshold");
  require(intensity_falloff_range_m > 0.0, "intensity_falloff_range_m");
  require(intensity_levels >= 2, "intensity_levels");
  require(beam_divergence_rad > 0.0 && beam_divergence_rad < 0.1, "beam_divergence_rad");
}

SpinningLidar::SpinningLidar(const SpinningLidarConfig& config) : config_(config) {
  config_.validate();
}

double SpinningLidar::detection_probability(double received_power) const {
  if (received_power <= 0.0) return 0.0;
  return 1.0 / (1.0 + std::pow(config_.detection_threshold / received_power,
                               config_.detection_steepness));
}

double SpinningLidar::surface_reflectivity(const SurfaceMaterial& material, const RayHit& hit,
                                           double cos_incidence, const MaterialTextures* textures) const {
  if (textures == nullptr || material.albedo <= 0.0) return material.reflectivity;
  const double footprint_m =
      hit.range_m * config_.beam_divergence_rad / std::max(cos_incidence, kMinFootprintCosine);
  return material.reflectivity * textures->albedo(hit.material, hit.surface_uv_m, footprint_m) / material.albedo;
}

float SpinningLidar::quantised_intensity(double reflectivity_cos, double range_m) const {
  const double falloff = range_m / config_.intensity_falloff_range_m;
  const double intensity = std::clamp(reflectivity_cos / (1.0 + falloff * falloff), 0.0, 1.0);
  const double top = config_.intensity_levels - 1;
  return static_cast<float>(std::round(intensity * top) / top);
}

LidarScanStats SpinningLidar::scan(const DeckWorld& world, const SeaSurface& sea,
                                   double sweep_start_s, const LidarPoseAt& T_D_lidar_at,
                                   std::uint64_t seed, hal::LidarScan& out,
                                   const MaterialTextures* textures) const {
  out.clear();
  out.stamp = from_seconds(sweep_start_s);
  out.sweep_duration = from_seconds(config_.sweep_duration_s());
  const std::vector<SurfaceMaterial>& materials = world.materials();
  LidarScanStats stats;
  RayHit hit;
  // The phase has its own stream, after the columns' (derive_seed(seed, column), column < columns).
  const double phase = config_.random_firing_phase
                           ? SplitMix64(derive_seed(seed, static_cast<std::uint64_t>(config_.columns()))).uniform()
                           : SpinningLidarConfig::kMidColumnPhase;
  for (int column = 0; column < config_.columns(); ++column) {
    // Each column draws from its own stream: a scan does not depend on how many returns came before.
    SplitMix64 rng(derive_seed(seed, static_cast<std::uint64_t>(column)));
    const double time_offset = config_.column_time_offset_s(column, phase);
    const Eigen::Isometry3d T_D_lidar = T_D_lidar_at(sweep_start_s + time_offset);
    const double azimuth = config_.column_azimuth_rad(column, phase);
    hal::LidarPoint point;
    point.time_offset_s = static_cast<float>(time_offset);
    for (int ring = 0; ring < config_.beams; ++ring) {
      const double elevation = config_.beam_elevation_rad(ring);
      const Eigen::Vector3d dir_lidar(std::cos(elevation) * std::cos(azimuth),
                                      std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      const Eigen::Vector3d dir_D = T_D_lidar.linear() * dir_lidar;
      if (!world.cast(T_D_lidar.translation(), dir_D, config_.max_range_m, sea, hit)) {
        ++stats.no_hit;
        continue;
      }
      const double cos_incidence = std::abs(hit.normal_D.dot(dir_D));
      const double reflectivity_cos =
          surface_reflectivity(materials[hit.material], hit, cos_incidence, textures) * cos_incidence;
      const double range_ratio = config_.detection_reference_range_m / hit.range_m;
      const double power = reflectivity_cos * range_ratio * range_ratio;
      // Draw both numbers whatever happens, so one return's fate does not shift the next's noise.
      const double detect_draw = rng.uniform();
      const double range = hit.range_m + config_.range_noise_std_m * rng.gaussian();
      if (detect_draw >= detection_probability(power)) {
        ++stats.undetected;
        continue;
      }
      if (range < config_.min_range_m || range > config_.max_range_m) {
        ++stats.no_hit;
        continue;
      }
      point.x = static_cast<float>(range * dir_lidar.x());
      point.y = static_cast<float>(range * dir_lidar.y());
      point.z = static_cast<float>(range * dir_lidar.z());
      point.intensity = quantised_intensity(reflectivity_cos, hit.range_m);
      point.ring = static_cast<std::uint16_t>(ring);
      if (out.push_back(point)) {
        ++stats.points;
      } else {
        ++stats.dropped_full;
      }
    }
  }
  return stats;
}

}  // namespace deckloc::sim
