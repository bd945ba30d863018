#pragma once
// A sensor's ground-truth extrinsic T_B_S(t): the nominal mounting, then any scheduled mount
// shifts (a bracket slipping after a hard bump), then a tiny high-frequency mount vibration:
//   T_B_S(t) = T_B_S_nominal * Shift_1(t) * ... * Shift_n(t) * Vibration(t).
// Shifts act in the sensor frame (a step of dx, dy, dz along the sensor's own axes). This is what
// the online calibration must track.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "sim_hal/motion/seeded_vibration.hpp"

namespace deckloc::sim::motion {

struct MountShift {
  double start_time_s = 0.0;
  // > 0. The step is blended in with a smoothstep over this time so the extrinsic is continuous
  // (and has no velocity jump) rather than teleporting between two frames.
  double ramp_duration_s = 0.2;
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();     // (dx, dy, dz) in S
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();      // (droll, dpitch, dyaw), ZYX
};

// Defaults: 0.01 deg and 0.1 mm peaks at 20-60 Hz, well below what calibration resolves but
// enough that an estimator cannot rely on an exactly rigid mount.
inline VibrationSpec default_mount_vibration() {
  VibrationSpec spec;
  spec.rotation_amplitude_deg = Eigen::Vector3d::Constant(0.01);
  spec.translation_amplitude_m = Eigen::Vector3d::Constant(0.0001);
  spec.min_frequency_hz = 20.0;
  spec.max_frequency_hz = 60.0;
  spec.components_per_axis = 2;
  return spec;
}

struct SensorMountConfig {
  Eigen::Isometry3d T_B_S_nominal = Eigen::Isometry3d::Identity();
  VibrationSpec vibration = default_mount_vibration();  // zero amplitudes for a rigid mount
  std::vector<MountShift> shifts;                        // applied in list order
};

class SensorMount {
 public:
  // Throws std::invalid_argument naming the shift index for a ramp that is not > 0 or a
  // non-finite value.
  explicit SensorMount(const SensorMountConfig& config);

  Eigen::Isometry3d T_B_S(double t_s) const;
  // The full step of a shift (its pose once the ramp has finished).
  static Eigen::Isometry3d shift_step(const MountShift& shift);

 private:
  SensorMountConfig config_;
  SeededVibration vibration_;
};

}  // namespace deckloc::sim::motion
