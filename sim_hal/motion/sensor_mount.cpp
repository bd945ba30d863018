#include "sim_hal/motion/sensor_mount.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim_hal/motion/angles.hpp"
#include "sim_hal/motion/euler_kinematics.hpp"

namespace deckloc::sim::motion {

namespace {

const SensorMountConfig& validated(const SensorMountConfig& config) {
  for (std::size_t i = 0; i < config.shifts.size(); ++i) {
    const MountShift& s = config.shifts[i];
    if (!(s.ramp_duration_s > 0.0) || !std::isfinite(s.ramp_duration_s) || !std::isfinite(s.start_time_s) ||
        !s.translation_m.allFinite() || !s.rotation_deg.allFinite()) {
      std::ostringstream message;
      message << "sensor mount: shift " << i << " needs a ramp > 0 and finite values, got ramp "
              << s.ramp_duration_s << " s at t0 = " << s.start_time_s << " s";
      throw std::invalid_argument(message.str());
    }
  }
  return config;
}

// 3u^2 - 2u^3: 0 -> 1 with zero slope at both ends.
double smoothstep(double u) {
  const double x = std::clamp(u, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// The shift's pose at fraction `f` of its ramp: translation scaled by f, rotation along the
// geodesic (angle-axis angle scaled by f), so f = 0 is identity and f = 1 the full step.
Eigen::Isometry3d partial_step(const Eigen::Isometry3d& step, double f) {
  const Eigen::AngleAxisd full_rotation(step.linear());
  Eigen::Isometry3d partial = Eigen::Isometry3d::Identity();
  partial.linear() = Eigen::AngleAxisd(f * full_rotation.angle(), full_rotation.axis()).toRotationMatrix();
  partial.translation() = f * step.translation();
  return partial;
}

}  // namespace

SensorMount::SensorMount(const SensorMountConfig& config)
    : config_(validated(config)), vibration_(config.vibration, "sensor mount vibration") {}

Eigen::Isometry3d SensorMount::shift_step(const MountShift& shift) {
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.linear() = rotation_from_roll_pitch_yaw(shift.rotation_deg * deg_to_rad(1.0));
  step.translation() = shift.translation_m;
  return step;
}

Eigen::Isometry3d SensorMount::T_B_S(double t_s) const {
  Eigen::Isometry3d T = config_.T_B_S_nominal;
  for (const MountShift& shift : config_.shifts) {
    const double fraction = smoothstep((t_s - shift.start_time_s) / shift.ramp_duration_s);
    if (fraction == 0.0) continue;
    T = T * (fraction == 1.0 ? shift_step(shift) : partial_step(shift_step(shift), fraction));
  }
  return T * vibration_.at(t_s).T_a_b;
}

}  // namespace deckloc::sim::motion
