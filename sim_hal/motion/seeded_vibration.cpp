#include "sim_hal/motion/seeded_vibration.hpp"

#include "sim_hal/motion/angles.hpp"
#include "sim_hal/motion/euler_kinematics.hpp"
#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim::motion {

namespace {
// One independent random stream per axis, so changing one axis's amplitude leaves the phases of
// the others unchanged.
enum Axis : std::uint64_t { kRoll, kPitch, kYaw, kX, kY, kZ };
}  // namespace

SeededVibration::SeededVibration(const VibrationSpec& spec, const char* label) {
  for (int i = 0; i < 3; ++i) {
    const auto axis = static_cast<std::uint64_t>(i);
    rotation_rad_[i] = band_limited_sinusoids(
        deg_to_rad(spec.rotation_amplitude_deg[i]), spec.min_frequency_hz, spec.max_frequency_hz,
        spec.components_per_axis, derive_seed(spec.seed, kRoll + axis), label);
    translation_m_[i] = band_limited_sinusoids(
        spec.translation_amplitude_m[i], spec.min_frequency_hz, spec.max_frequency_hz,
        spec.components_per_axis, derive_seed(spec.seed, kX + axis), label);
  }
}

Kinematics SeededVibration::at(double t_s) const {
  EulerAngleMotion euler;
  Kinematics k;
  for (int i = 0; i < 3; ++i) {
    const ScalarMotion angle = evaluate_sinusoids(rotation_rad_[i], t_s);
    euler.angles_rad[i] = angle.value;
    euler.rates_radps[i] = angle.rate;
    euler.accelerations_radps2[i] = angle.acceleration;
    const ScalarMotion offset = evaluate_sinusoids(translation_m_[i], t_s);
    k.T_a_b.translation()[i] = offset.value;
    k.velocity_a[i] = offset.rate;
    k.acceleration_a[i] = offset.acceleration;
  }
  const RotationMotion rotation = rotation_motion_from_euler(euler);
  k.T_a_b.linear() = rotation.R_a_b;
  k.angular_velocity_b = rotation.angular_velocity_b;
  k.angular_acceleration_b = rotation.angular_acceleration_b;
  return k;
}

}  // namespace deckloc::sim::motion
