#pragma once
// A small seeded 6-DoF oscillation of a frame about its rest pose: each of roll, pitch, yaw and
// x, y, z is a band-limited sum of sinusoids with random phases (sinusoid.hpp). Airframe shake and
// sensor-mount vibration are both this, with different amplitudes and bands.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim_hal/motion/kinematics.hpp"
#include "sim_hal/motion/sinusoid.hpp"

namespace deckloc::sim::motion {

struct VibrationSpec {
  Eigen::Vector3d rotation_amplitude_deg = Eigen::Vector3d::Zero();  // peak (roll, pitch, yaw)
  Eigen::Vector3d translation_amplitude_m = Eigen::Vector3d::Zero();  // peak (x, y, z)
  double min_frequency_hz = 1.0;  // > 0
  double max_frequency_hz = 5.0;  // >= min_frequency_hz
  int components_per_axis = 3;    // >= 1
  std::uint64_t seed = 1;
};

class SeededVibration {
 public:
  // `label` names the owner in std::invalid_argument messages.
  SeededVibration(const VibrationSpec& spec, const char* label);

  // The vibrating frame v in its rest frame r: T_r_v with analytic derivatives.
  Kinematics at(double t_s) const;

 private:
  std::array<std::vector<Sinusoid>, 3> rotation_rad_;      // roll, pitch, yaw
  std::array<std::vector<Sinusoid>, 3> translation_m_;  // x, y, z
};

}  // namespace deckloc::sim::motion
