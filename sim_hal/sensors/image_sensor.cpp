#include "sim_hal/sensors/image_sensor.hpp"

#include <algorithm>
#include <cmath>

#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim {

namespace {
constexpr double kFullScaleGray = 255.0;
constexpr std::uint64_t kNormalTableSeed = 0x4E6F697365ull;  // fixed: the table is part of the model
// Radiance below this is treated as black when choosing the auto gain (avoids a division by 0).
constexpr double kMinMeanRadiance = 1e-6;
}  // namespace

ImageSensor::ImageSensor(const ImageSensorConfig& config) : config_(config) {
  SplitMix64 rng(kNormalTableSeed);
  for (float& v : normal_table_) v = static_cast<float>(rng.gaussian());
}

double ImageSensor::gain(const ExposureConfig& exposure, double mean_radiance,
                        double highlight_radiance) {
  if (exposure.mode == ExposureMode::kFixed) return exposure.fixed_gain;
  double wanted =
      exposure.target_mean_gray / (kFullScaleGray * std::max(mean_radiance, kMinMeanRadiance));
  if (highlight_radiance > kMinMeanRadiance) {
    wanted = std::min(wanted, exposure.highlight_gray / (kFullScaleGray * highlight_radiance));
  }
  return std::clamp(wanted, exposure.min_gain, exposure.max_gain);
}

void ImageSensor::expose_row(const float* radiance, int width, double gain,
                             std::uint64_t row_seed, std::uint8_t* gray) const {
  using Double2 = double __attribute__((vector_size(16)));
  SplitMix64 rng(row_seed);
  const double well = config_.full_well_electrons;
  const double read_sq = config_.read_noise_electrons * config_.read_noise_electrons;
  const double gray_per_electron = gain * kFullScaleGray / well;
  // Two pixels at a time in SIMD lanes, the noise drawn in pixel order: the same operations per
  // pixel as the scalar loop below (clamps as std::clamp gives them), so the same gray levels.
  const Double2 zero = {0.0, 0.0}, one = {1.0, 1.0}, full = {kFullScaleGray, kFullScaleGray};
  const auto clamp2 = [](const Double2& v, const Double2& lo, const Double2& hi) {
    const Double2 up = v < lo ? lo : v;
    return hi < up ? hi : up;
  };
  int x = 0;
  for (; x + 1 < width; x += 2) {
    const double noise0 = normal_table_[rng.next() >> (64 - kNormalTableBits)];
    const double noise1 = normal_table_[rng.next() >> (64 - kNormalTableBits)];
    const Double2 r = {static_cast<double>(radiance[x]), static_cast<double>(radiance[x + 1])};
    const Double2 mu = clamp2(r, zero, one) * well;
    const Double2 shot_sq = mu + read_sq;
    const Double2 sigma = {std::sqrt(shot_sq[0]), std::sqrt(shot_sq[1])};
    const Double2 electrons = mu + sigma * Double2{noise0, noise1};
    const Double2 level = clamp2(electrons * gray_per_electron, zero, full) + 0.5;
    gray[x] = static_cast<std::uint8_t>(level[0]);
    gray[x + 1] = static_cast<std::uint8_t>(level[1]);
  }
  for (; x < width; ++x) {
    // Light beyond the full well saturates the pixel before the noise is read out.
    const double mu = std::clamp(static_cast<double>(radiance[x]), 0.0, 1.0) * well;
    const double noise = normal_table_[rng.next() >> (64 - kNormalTableBits)];
    const double electrons = mu + std::sqrt(mu + read_sq) * noise;
    gray[x] = static_cast<std::uint8_t>(
        std::clamp(electrons * gray_per_electron, 0.0, kFullScaleGray) + 0.5);
  }
}

}  // namespace deckloc::sim
