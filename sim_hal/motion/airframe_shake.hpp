#pragma once
// The airframe rocking on its gear and tyres while taxiing over the deck: small roll, pitch and
// heave of the body relative to its taxi pose, 1-5 Hz, seeded random phases. It runs for the
// whole scenario (engines turning), also while the aircraft stands. Applied on the right:
// T_D_B(t) = T_D_taxi(t) * T_taxi_B(t), T_taxi_B = the shake.
#include <cstdint>

#include "sim_hal/motion/kinematics.hpp"
#include "sim_hal/motion/seeded_vibration.hpp"

namespace deckloc::sim::motion {

struct AirframeShakeConfig {
  double shake_scale = 1.0;           // >= 0 multiplies all amplitudes; 0 disables, ~3 = rough deck
  double roll_amplitude_deg = 0.3;    // >= 0 peak roll at scale 1
  double pitch_amplitude_deg = 0.3;   // >= 0 peak pitch at scale 1
  double heave_amplitude_m = 0.01;    // >= 0 peak heave at scale 1
  double min_frequency_hz = 1.0;      // > 0
  double max_frequency_hz = 5.0;      // >= min_frequency_hz
  int components_per_axis = 3;        // >= 1
  std::uint64_t seed = 1;
};

class AirframeShake {
 public:
  // Throws std::invalid_argument for a negative scale or amplitude, or a bad band.
  explicit AirframeShake(const AirframeShakeConfig& config);

  // T_taxi_B: the shaken body in its unshaken taxi frame.
  Kinematics body_in_taxi_frame(double t_s) const { return vibration_.at(t_s); }

 private:
  SeededVibration vibration_;
};

// T_D_B = T_D_taxi * T_taxi_B with derivatives composed.
inline Kinematics apply_shake(const Kinematics& taxi_in_deck, const Kinematics& shake) {
  return compose(taxi_in_deck, shake);
}

}  // namespace deckloc::sim::motion
