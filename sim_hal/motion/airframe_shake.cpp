#include "sim_hal/motion/airframe_shake.hpp"

#include <sstream>
#include <stdexcept>

namespace deckloc::sim::motion {

namespace {

VibrationSpec shake_spec(const AirframeShakeConfig& config) {
  if (!(config.shake_scale >= 0.0) || !(config.roll_amplitude_deg >= 0.0) ||
      !(config.pitch_amplitude_deg >= 0.0) || !(config.heave_amplitude_m >= 0.0)) {
    std::ostringstream message;
    message << "airframe shake: scale and amplitudes must be >= 0, got scale " << config.shake_scale
            << ", roll " << config.roll_amplitude_deg << " deg, pitch " << config.pitch_amplitude_deg
            << " deg, heave " << config.heave_amplitude_m << " m";
    throw std::invalid_argument(message.str());
  }
  VibrationSpec spec;
  spec.rotation_amplitude_deg = config.shake_scale *
                                Eigen::Vector3d(config.roll_amplitude_deg, config.pitch_amplitude_deg, 0.0);
  spec.translation_amplitude_m = config.shake_scale * Eigen::Vector3d(0.0, 0.0, config.heave_amplitude_m);
  spec.min_frequency_hz = config.min_frequency_hz;
  spec.max_frequency_hz = config.max_frequency_hz;
  spec.components_per_axis = config.components_per_axis;
  spec.seed = config.seed;
  return spec;
}

}  // namespace

AirframeShake::AirframeShake(const AirframeShakeConfig& config)
    : vibration_(shake_spec(config), "airframe shake") {}

}  // namespace deckloc::sim::motion
