// The deck's tie-down fittings as a texture: a box filter of dark squares in a grid, exact at a
// point, conserving their area under any footprint, and sharp across a foreshortened footprint.
#include <gtest/gtest.h>

#include "sim_hal/sensors/material_textures.hpp"

namespace deckloc::sim {
namespace {

constexpr double kPitch = 1.5, kHalf = 0.08;

MaterialTextures fittings_only() {
  MaterialTextureConfig config;
  config.wear.fitting_pitch_m = kPitch;
  config.wear.fitting_half_size_m = kHalf;
  return MaterialTextures(config);
}

TEST(SensorsMaterialTextures, FittingCoverageIsExactForAPointSample) {
  const MaterialTextures t = fittings_only();
  const SurfaceFootprint point = SurfaceFootprint::round(0.0);
  EXPECT_DOUBLE_EQ(t.fitting_coverage({3 * kPitch, -2 * kPitch}, point), 1.0);
  EXPECT_DOUBLE_EQ(t.fitting_coverage({3 * kPitch + 0.9 * kHalf, 0.0}, point), 1.0);
  EXPECT_DOUBLE_EQ(t.fitting_coverage({3 * kPitch + 1.1 * kHalf, 0.0}, point), 0.0);
  EXPECT_DOUBLE_EQ(t.fitting_coverage({0.5 * kPitch, 0.5 * kPitch}, point), 0.0);
}

// Averaged over the deck, the filtered fittings cover their true area fraction whatever the
// footprint: the filter blurs them but neither loses nor invents any.
TEST(SensorsMaterialTextures, FittingFilterConservesArea) {
  const MaterialTextures t = fittings_only();
  const double area_fraction = (2 * kHalf) * (2 * kHalf) / (kPitch * kPitch);
  for (double footprint : {0.01, 0.05, 0.3}) {
    double sum = 0.0;
    const int n = 600;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        sum += t.fitting_coverage({(i + 0.5) * kPitch / n, (j + 0.5) * kPitch / n},
                                  SurfaceFootprint::round(footprint));
      }
    }
    EXPECT_NEAR(sum / (n * n), area_fraction, 0.02 * area_fraction) << "footprint " << footprint;
  }
}

// A footprint 1 m long along x and 1 cm wide: across it the fitting keeps its sharp edge, along
// it the fitting is spread over the footprint's length.
TEST(SensorsMaterialTextures, ForeshortenedFootprintKeepsFittingsSharpAcross) {
  const MaterialTextures t = fittings_only();
  SurfaceFootprint f;
  f.major_m = 1.0;
  f.minor_m = 0.01;
  f.major_direction_uv = {2.0, 0.0};  // not normalised: the texture normalises it
  EXPECT_NEAR(t.fitting_coverage({0.0, 0.0}, f), 2 * kHalf / f.major_m, 1e-12);
  EXPECT_NEAR(t.fitting_coverage({0.0, kHalf + 0.006}, f), 0.0, 1e-12);  // past the edge across
  EXPECT_NEAR(t.fitting_coverage({0.3, 0.0}, f), 2 * kHalf / f.major_m, 1e-12);  // still inside along
}

TEST(SensorsMaterialTextures, NoFittingsWhenThePitchIsZero) {
  MaterialTextureConfig config;
  config.wear.fitting_pitch_m = 0.0;
  const MaterialTextures t(config);
  EXPECT_EQ(t.fitting_coverage({0.0, 0.0}, SurfaceFootprint::round(0.0)), 0.0);
}

}  // namespace
}  // namespace deckloc::sim
