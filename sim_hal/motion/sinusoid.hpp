#pragma once
// Sums of sinusoids x(t) = sum_k A_k sin(2 pi t / T_k + phi_k) with exact derivatives: the sea
// state, the airframe shake and the mount vibration are all built from them.
#include <cstdint>
#include <vector>

namespace deckloc::sim::motion {

struct Sinusoid {
  double amplitude = 0.0;  // peak value, in the unit of the quantity it drives
  double period_s = 1.0;   // > 0
  double phase_rad = 0.0;  // phase at t = 0; zero phase means x(0) = 0
};

struct ScalarMotion {
  double value = 0.0;
  double rate = 0.0;          // dx/dt
  double acceleration = 0.0;  // d2x/dt2
};

ScalarMotion evaluate_sinusoids(const std::vector<Sinusoid>& components, double t_s);

// Multiplies every amplitude (e.g. degrees to radians, or a sea-state scale).
std::vector<Sinusoid> scaled_sinusoids(std::vector<Sinusoid> components, double factor);

// `count` components with frequencies at the centres of equal sub-bands of
// [min_frequency_hz, max_frequency_hz], each of amplitude peak_amplitude / count (so the sum never
// exceeds peak_amplitude), with phases uniform in [0, 2 pi) drawn from `seed`. Empty when the
// amplitude is zero. Throws std::invalid_argument on a bad band or count; `what` names `label`.
std::vector<Sinusoid> band_limited_sinusoids(double peak_amplitude, double min_frequency_hz,
                                             double max_frequency_hz, int count, std::uint64_t seed,
                                             const char* label);

// Throws std::invalid_argument naming `label` and the index when a period is not > 0 or a value
// is not finite.
void validate_sinusoids(const std::vector<Sinusoid>& components, const char* label);

}  // namespace deckloc::sim::motion
