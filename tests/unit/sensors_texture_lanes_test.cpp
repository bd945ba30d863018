// The renderer's four-lane texture path (planar block rows) against the per-sample path: every
// lane must be exactly the scalar albedo, for the deck's wear layers and fittings as for a plain
// textured material, over footprints from sub-millimetre to metres (octaves whole, fading, gone).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sim_hal/sensors/material_textures.hpp"

namespace deckloc::sim {
namespace {

std::vector<SurfaceMaterial> materials() {
  SurfaceMaterial deck{"non_skid", SurfaceKind::kDeck, 0.22f, 0.1f, 0.4f, 0.5f, 0.05f};
  SurfaceMaterial metal{"island_metal", SurfaceKind::kStructure, 0.4f, 0.35f, 0.15f, 1.5f, 0.2f};
  SurfaceMaterial flat{"flat", SurfaceKind::kStructure, 0.5f, 0.3f, 0.0f, 1.0f, 0.0f};
  return {deck, metal, flat};
}

TEST(SensorsTextureLanes, EveryLaneEqualsTheScalarAlbedo) {
  MaterialTextures textures;
  textures.update(materials());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-160.0, 160.0), unit(0.0, 1.0), log_footprint(-8.0, 1.0);
  int compared = 0, near_fitting = 0;
  for (std::uint16_t material = 0; material < 3; ++material) {
    for (int trial = 0; trial < 4000; ++trial) {
      // Four nearby samples like a block row, with footprints spread around one scale.
      const double scale = std::exp(log_footprint(rng));
      const Eigen::Vector2d start(coordinate(rng), coordinate(rng));
      MaterialTextures::FootprintLanes lanes;
      MaterialTextures::Lanes<CoarseAlbedo> coarse;
      MaterialTextures::Lanes<SurfaceFootprint> footprints;
      MaterialTextures::Lanes<Eigen::Vector2d> uv;
      double u[4], v[4], major[4], minor[4], du[4], dv[4];
      for (int k = 0; k < 4; ++k) {
        uv[k] = start + Eigen::Vector2d(k * scale, 0.3 * k * scale);
        footprints[k].minor_m = scale * (0.5 + unit(rng));
        footprints[k].major_m = footprints[k].minor_m * (1.0 + 20.0 * unit(rng));
        footprints[k].major_direction_uv = Eigen::Vector2d(unit(rng) - 0.5, unit(rng) - 0.5);
        u[k] = uv[k].x(), v[k] = uv[k].y(), major[k] = footprints[k].major_m, minor[k] = footprints[k].minor_m;
        du[k] = footprints[k].major_direction_uv.x(), dv[k] = footprints[k].major_direction_uv.y();
      }
      const auto lanes_of = [](const double* a) {
        return simd::Double4{simd::Double2{a[0], a[1]}, simd::Double2{a[2], a[3]}};
      };
      lanes.major_m = lanes_of(major), lanes.minor_m = lanes_of(minor);
      lanes.major_u = lanes_of(du), lanes.major_v = lanes_of(dv);
      // Half the trials with the coarse parts interpolated, as the renderer's planar blocks do.
      AlbedoSplit split;
      if (trial % 2 == 1) {
        split = textures.split(material, 8.0 * 4.0 * scale);
        for (int k = 0; k < 4; ++k) coarse[k] = textures.coarse(material, uv[k], split);
      }
      const simd::Double4 got = textures.albedo_lanes(material, lanes_of(u), lanes_of(v), lanes, split, coarse);
      for (int k = 0; k < 4; ++k) {
        const double want = textures.albedo(material, uv[k], footprints[k], split, coarse[k]);
        ASSERT_EQ(got[k], want) << "material " << material << " lane " << k << " footprint " << major[k];
        ++compared;
        near_fitting += material == 0 && textures.fitting_coverage(uv[k], footprints[k]) > 0.0;
      }
    }
  }
  EXPECT_EQ(compared, 3 * 4000 * 4);
  EXPECT_GT(near_fitting, 100);  // the lanes' fitting early out was passed, not only taken
}

}  // namespace
}  // namespace deckloc::sim
