#pragma once
// The simulated 32-beam spinning lidar of the paper (§5): beams evenly spaced from -14 to +18
// degrees, 1 degree azimuth step, 10 Hz, returns from 0.3 to 130 m.
//
// Sweep convention (the one KITTI/Velodyne data and sim_hal/replay assume): the head spins
// clockwise seen from above (azimuth atan2(y, x) decreasing), starting and ending pointing
// backwards (azimuth +-180 degrees) and facing forward (0) at mid-sweep. Column c is fired at
// time_offset (c + phase) / columns x sweep duration from the lidar pose at that instant, so a
// moving lidar's scan is distorted exactly as a real one's; each point is in the lidar frame at
// its own capture time. The sea is taken at the instant given (its motion within 0.1 s is
// irrelevant to a lidar that barely sees it).
// The firing phase in [0, 1) is drawn anew for every sweep: a real head's firings are not locked
// to the azimuth where its driver starts a sweep, so the columns of two sweeps do not fall on the
// same azimuths. (With phase 0.5 in every sweep, the rings crossed a deck stripe at the same
// quantised azimuths sweep after sweep, and while the aircraft crept the lidar odometry took the
// slow drift of that aliasing for motion: +-6 cm per sweep at the end of `nominal`, +-3 cm now.)
//
// Returns: the received power of a Lambertian target is P = reflectivity cos(incidence) (R0/r)^2.
// A return is reported with probability 1 / (1 + (P0 / P)^k): 50 % at the detection threshold P0,
// so water (low reflectivity, grazing, far) mostly gives nothing. Range noise is Gaussian.
// Intensity = reflectivity cos(incidence) / (1 + (r / r_i)^2), 0..1, quantised to 8 bits.
// Given the camera's material textures, a surface's reflectivity varies with the same pattern as
// its albedo (stains, wear, tyre marks, fittings: at the lidar's wavelength paint, oil and rubber
// differ as they do in gray level), averaged over the beam's footprint; without them it is one
// value per material.
#include <cstddef>
#include <cstdint>
#include <functional>

#include <Eigen/Geometry>

#include "hal/messages.hpp"
#include "sim_hal/sensors/material_textures.hpp"
#include "sim_hal/world/deck_world.hpp"

namespace deckloc::sim {

struct SpinningLidarConfig {
  int beams = 32;                    // ring 0 = lowest beam
  double min_elevation_deg = -14.0;
  double max_elevation_deg = 18.0;
  double azimuth_step_deg = 1.0;     // 360 columns
  double rate_hz = 10.0;
  double min_range_m = 0.3;
  double max_range_m = 130.0;
  double range_noise_std_m = 0.02;
  // Detection: a reflectivity-0.1 target at normal incidence is seen half the time at 100 m.
  double detection_reference_range_m = 100.0;  // R0
  double detection_threshold = 0.1;            // P0
  double detection_steepness = 4.0;            // k: from 10 % to 90 % over a factor 3 in power
  double intensity_falloff_range_m = 80.0;     // r_i: the range where intensity has halved
  int intensity_levels = 256;                  // 8-bit intensity as a real sensor reports it
  // Full beam divergence: the footprint on a surface is range x this / cos(incidence) across
  // (a VLP-32C-class sensor: ~3 mrad).
  double beam_divergence_rad = 0.003;
  // Draw each sweep's firing phase (see above); false fires every sweep at phase 0.5.
  bool random_firing_phase = true;

  int columns() const;
  std::size_t max_points() const { return static_cast<std::size_t>(beams) * columns(); }
  double sweep_duration_s() const { return 1.0 / rate_hz; }
  double beam_elevation_rad(int ring) const;
  // Column c at firing phase `phase` in [0, 1): azimuth and time offset within the sweep.
  static constexpr double kMidColumnPhase = 0.5;
  double column_azimuth_rad(int column, double phase = kMidColumnPhase) const;
  double column_time_offset_s(int column, double phase = kMidColumnPhase) const;
  void validate() const;  // throws std::invalid_argument naming the bad field
};

struct LidarScanStats {
  std::size_t points = 0;        // pushed into the scan
  std::size_t dropped_full = 0;  // returns lost because the scan was full
  std::size_t no_hit = 0;        // sky, or nothing within range
  std::size_t undetected = 0;    // a surface too weak to detect (mostly water)
};

// The lidar pose in D at absolute time t (seconds, the same base as sweep_start_s).
using LidarPoseAt = std::function<Eigen::Isometry3d(double t_s)>;

class SpinningLidar {
 public:
  explicit SpinningLidar(const SpinningLidarConfig& config = {});

  // Casts the sweep starting at sweep_start_s into `out` (cleared first; its capacity is never
  // grown: returns that do not fit are counted in dropped_full). Sets stamp and sweep_duration.
  // The same seed gives the same scan.
  // `textures`, when given (updated with the world's materials), modulate each surface's
  // reflectivity as they modulate its albedo.
  LidarScanStats scan(const DeckWorld& world, const SeaSurface& sea, double sweep_start_s,
                      const LidarPoseAt& T_D_lidar_at, std::uint64_t seed, hal::LidarScan& out,
                      const MaterialTextures* textures = nullptr) const;

  const SpinningLidarConfig& config() const { return config_; }

 private:
  double detection_probability(double received_power) const;
  float quantised_intensity(double reflectivity_cos, double range_m) const;
  double surface_reflectivity(const SurfaceMaterial& material, const RayHit& hit, double cos_incidence,
                              const MaterialTextures* textures) const;

  SpinningLidarConfig config_;
};

}  // namespace deckloc::sim
