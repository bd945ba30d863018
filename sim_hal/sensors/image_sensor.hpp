#pragma once
// The camera's sensor: exposure gain, photon (shot) noise, read noise and 8-bit quantisation.
//
// At gain g, radiance L collects mu = L full_well electrons (L = 1 fills the well at g = 1), and
// the gray level is g (255 / full_well) (mu + sqrt(mu + read^2) N(0, 1)), rounded and clipped to
// 0..255. The noise is the Gaussian limit of Poisson shot noise plus read noise: it grows with the
// signal, and a high gain (night) amplifies it. Defaults are a Sony IMX174-class sensor (5.86 um
// pixels): 32 ke- full well, 7 e- read noise.
#include <array>
#include <cstdint>

#include "sim_hal/sensors/scene_lighting.hpp"

namespace deckloc::sim {

struct ImageSensorConfig {
  double full_well_electrons = 32000.0;
  double read_noise_electrons = 7.0;
};

class ImageSensor {
 public:
  explicit ImageSensor(const ImageSensorConfig& config);

  // The gain that the exposure settings choose for a frame whose metered mean radiance is given.
  // highlight_radiance: the radiance that highlight_fraction of the pixels exceed (0: no cap).
  static double gain(const ExposureConfig& exposure, double mean_radiance,
                     double highlight_radiance = 0.0);

  // Converts one row of radiance to gray. The noise depends only on row_seed, so rows can be
  // exposed by any thread in any order and a frame is the same for the same seed.
  void expose_row(const float* radiance, int width, double gain, std::uint64_t row_seed,
                  std::uint8_t* gray) const;

 private:
  // A table of standard normal samples indexed by a fast random integer: a Box-Muller per pixel
  // would cost as much as the shading.
  static constexpr int kNormalTableBits = 12;
  std::array<float, 1u << kNormalTableBits> normal_table_{};
  ImageSensorConfig config_;
};

}  // namespace deckloc::sim
