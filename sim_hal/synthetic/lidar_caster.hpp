#pragma once
// A spinning multi-beam lidar ray-cast against the synthetic scene.
//
// The sweep follows the convention the KITTI replay assumes (kitti_replay_backend.hpp): it spins
// clockwise seen from above, starting and ending pointing backwards (azimuth atan2(y, x) = +-pi)
// and facing forward at mid-sweep. Each azimuth column is cast from the lidar pose at its own
// capture time, so a scan of a moving vehicle carries the same motion distortion a real one does,
// and its points are in the lidar frame at their capture time.
#include <Eigen/Geometry>

#include "hal/messages.hpp"
#include "sim_hal/synthetic/synthetic_random.hpp"
#include "sim_hal/synthetic/synthetic_scene.hpp"
#include "sim_hal/synthetic/synthetic_trajectory.hpp"

namespace deckloc::sim {

struct SpinningLidarModel {
  int beams = 16;                    // >= 1; evenly spaced in elevation
  double min_elevation_deg = -15.0;  // lowest beam
  double max_elevation_deg = 15.0;   // highest beam
  double azimuth_step_deg = 1.0;     // columns per sweep = 360 / step
  double sweep_duration_s = 0.1;     // 10 Hz
  double min_range_m = 0.3;          // returns nearer or farther are dropped
  double max_range_m = 100.0;
  double range_noise_std_m = 0.01;     // Gaussian, along the beam
  double beam_divergence_rad = 0.003;  // sets the texture footprint the intensity averages over
  // Reported intensity = floor + gain * albedo: reflectivity follows the painted texture, which
  // is what mutual-information calibration exploits.
  double intensity_floor = 0.05;
  double intensity_gain = 0.9;

  int columns() const;
  std::size_t max_points() const { return static_cast<std::size_t>(beams) * columns(); }
};

// Casts the sweep that starts at sweep_start_s into `out` (reserve()d for model.max_points()):
// sets stamp and sweep_duration, ring = beam index (0 = lowest), time_offset_s per column.
// `rng` supplies the range noise.
void cast_lidar_sweep(const SyntheticScene& scene, const SpinningLidarModel& model,
                      const SyntheticTrajectory& trajectory, const Eigen::Isometry3d& T_body_lidar,
                      double sweep_start_s, SplitMix64& rng, hal::LidarScan& out);

}  // namespace deckloc::sim
