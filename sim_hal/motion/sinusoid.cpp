#include "sim_hal/motion/sinusoid.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sim_hal/motion/angles.hpp"
#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim::motion {

ScalarMotion evaluate_sinusoids(const std::vector<Sinusoid>& components, double t_s) {
  ScalarMotion sum;
  for (const Sinusoid& c : components) {
    const double omega = kTwoPi / c.period_s;
    const double angle = omega * t_s + c.phase_rad;
    const double s = std::sin(angle), co = std::cos(angle);
    sum.value += c.amplitude * s;
    sum.rate += c.amplitude * omega * co;
    sum.acceleration -= c.amplitude * omega * omega * s;
  }
  return sum;
}

std::vector<Sinusoid> scaled_sinusoids(std::vector<Sinusoid> components, double factor) {
  for (Sinusoid& c : components) c.amplitude *= factor;
  return components;
}

std::vector<Sinusoid> band_limited_sinusoids(double peak_amplitude, double min_frequency_hz,
                                             double max_frequency_hz, int count, std::uint64_t seed,
                                             const char* label) {
  if (!(min_frequency_hz > 0.0) || !(max_frequency_hz >= min_frequency_hz) ||
      !std::isfinite(max_frequency_hz) || count < 1 || !std::isfinite(peak_amplitude)) {
    std::ostringstream message;
    message << label << ": need 0 < min frequency <= max frequency and at least one component, got ["
            << min_frequency_hz << ", " << max_frequency_hz << "] Hz with " << count
            << " components and amplitude " << peak_amplitude;
    throw std::invalid_argument(message.str());
  }
  std::vector<Sinusoid> components;
  if (peak_amplitude == 0.0) return components;
  SplitMix64 rng(seed);
  const double sub_band_hz = (max_frequency_hz - min_frequency_hz) / count;
  for (int k = 0; k < count; ++k) {
    const double frequency_hz = min_frequency_hz + (k + 0.5) * sub_band_hz;
    components.push_back({peak_amplitude / count, 1.0 / frequency_hz, rng.uniform(0.0, kTwoPi)});
  }
  return components;
}

void validate_sinusoids(const std::vector<Sinusoid>& components, const char* label) {
  for (std::size_t i = 0; i < components.size(); ++i) {
    const Sinusoid& c = components[i];
    if (!(c.period_s > 0.0) || !std::isfinite(c.period_s) || !std::isfinite(c.amplitude) ||
        !std::isfinite(c.phase_rad)) {
      std::ostringstream message;
      message << label << " component " << i << ": period must be > 0 and values finite, got period "
              << c.period_s << " s, amplitude " << c.amplitude << ", phase " << c.phase_rad << " rad";
      throw std::invalid_argument(message.str());
    }
  }
}

}  // namespace deckloc::sim::motion
