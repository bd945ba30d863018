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
  SplitMix64 rng(row_seed);
  const double well = config_.full_well_electrons;
  const double read_sq = config_.read_noise_electrons * config_.read_noise_electrons;
  const double gray_per_electron = gain * kFullScaleGray / well;
  for (int x = 0; x < width; ++x) {
    // Light beyond the full well saturates the pixel before the noise is read out.
    const double mu = std::clamp(static_cast<double>(radiance[x]), 0.0, 1.0) * well;
    const double noise = normal_table_[rng.next() >> (64 - kNormalTableBits)];
    const double electrons = mu + std::sqrt(mu + read_sq) * noise;
    gray[x] = static_cast<std::uint8_t>(
        std::clamp(electrons * gray_per_electron, 0.0, kFullScaleGray) + 0.5);
  }
}

}  // namespace deckloc::sim
