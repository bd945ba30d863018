#pragma once
// The albedo of the synthetic ground and boxes: multi-scale value noise plus painted stripes.
//
// Rendering takes one ray per pixel, so a texture with detail finer than a pixel's footprint on
// the surface would alias (shimmering, false features that a VO front end would track). The
// texture is therefore evaluated band-limited: each noise octave fades to its mean as its
// lattice approaches the Nyquist limit of the footprint, and the stripes are box-filtered
// analytically over the footprint's extent across them. The lidar samples the same texture with
// its own (beam) footprint.
#include <array>
#include <cstdint>
#include <vector>

#include "sim_hal/synthetic/simd_lanes.hpp"

namespace deckloc::sim {

struct TextureOptions {
  double mean_albedo = 0.45;      // [0, 1]; the texture's mean reflectance
  double noise_amplitude = 0.40;  // largest albedo swing of the noise around the mean
  // Value noise: random values on a square lattice, smoothly interpolated; features are about one
  // lattice cell across. Each octave halves the cell: 2 m ... 6.25 cm by default.
  double coarsest_cell_m = 2.0;
  int octaves = 6;
  // Amplitude ratio of each octave to the previous one; near 1 keeps fine detail strong, which
  // gives a feature tracker corners on the near ground.
  double persistence = 0.85;
  // Painted lines, two families at right angles (period along u, then along v). 0 = none.
  double stripe_period_u_m = 6.0;
  double stripe_period_v_m = 10.0;
  double stripe_width_m = 0.25;
  double stripe_albedo = 0.9;
};

// The patch of surface one sample stands for. A pixel seen at a slant covers a long thin patch:
// the noise, which has no direction, is filtered by the patch's longest extent (never aliasing),
// while each stripe family is filtered by the patch's extent across it, so a line seen end-on
// stays sharp instead of smearing.
struct TextureFootprint {
  double isotropic_m = 0.0;  // largest extent
  double along_u_m = 0.0;    // extent along the u axis
  double along_v_m = 0.0;    // extent along the v axis

  static TextureFootprint round(double diameter_m) { return {diameter_m, diameter_m, diameter_m}; }
};

class ProceduralTexture {
 public:
  ProceduralTexture(const TextureOptions& options, std::uint64_t seed);

  // Mean albedo in [0, 1] over the footprint around (u, v) (metres on the surface).
  double albedo(double u, double v, const TextureFootprint& footprint) const;

  // The same albedo with octaves [0, coarse_octaves) supplied by the caller as their sum
  // `coarse_noise` (from coarse_noise(), usually interpolated between nearby points: a renderer
  // evaluates the slowly varying octaves at a block's corners only).
  double albedo(double u, double v, const TextureFootprint& footprint, int coarse_octaves,
                double coarse_noise) const;
  // Number of leading octaves whose lattice cell is at least cell_m.
  int octaves_coarser_than(double cell_m) const;
  // Sum of octaves [0, coarse_octaves), unfiltered: only for octaves far coarser than the
  // footprint, which the filter keeps whole anyway.
  double coarse_noise(double u, double v, int coarse_octaves) const;
  int octave_count() const { return static_cast<int>(octaves_.size()); }

  // Four samples at once (a renderer's row of a pixel block), each lane exactly what albedo() with
  // a round footprint of lane's size returns: the octaves are evaluated for the four lanes in
  // SIMD registers, and an octave that is filtered out in every lane is not evaluated at all.
  static constexpr int kLanes = simd::kLanes;
  // The lanes' footprints as the band limit uses them, computed once for all the textures sampled
  // at the same four points (a deck pixel samples four).
  struct LaneFootprint {
    simd::Double4 footprint_m;
    simd::Float4 per_footprint;  // 1 / footprint, in float as noise() has it
    float most_per_footprint;    // over the lanes: the finest octave any lane keeps
    float least_per_footprint;   // the finest octave every lane keeps whole
    explicit LaneFootprint(const simd::Double4& footprint);
  };
  // u, v: the float coordinates noise() would convert the samples' uv to.
  simd::Double4 albedo_lanes(const simd::Float4& u, const simd::Float4& v, const LaneFootprint& footprint,
                             int coarse_octaves, const simd::Float4& coarse_noise) const;
  // The noise sum of octaves [first, octave_count()) per lane, as noise() would give.
  simd::Float4 fine_noise_lanes(const simd::Float4& u, const simd::Float4& v, const LaneFootprint& footprint,
                                int first) const;
  bool has_stripes() const { return has_stripes_; }
  const TextureOptions& options() const { return options_; }

 private:
  // Evaluated in float: albedo needs ~1e-4, and float halves the lattice's cache footprint.
  struct Octave {
    float cell_m;     // lattice spacing
    float amplitude;  // normalised so the amplitudes sum to 1
    // Lattice coordinates = [a -b; b a] (u, v) + offset: a rotation (so octaves share no lattice
    // axes) scaled by 1 / cell_m, and a shift that decorrelates the octaves.
    float a, b;
    float offset_u, offset_v;
  };
  struct StripeFamily {
    double period, inv_period, width;  // period 0: no stripes
    static StripeFamily make(double period, double width);
    double coverage(double x, double filter_width) const;
  };
  float value_noise(const Octave& octave, float u, float v) const;
  double noise(double u, double v, double footprint_m, int first, int end) const;
  double stripe_coverage(double u, double v, const TextureFootprint& footprint) const;

  TextureOptions options_;
  StripeFamily stripes_u_, stripes_v_;
  bool has_stripes_;  // false: albedo skips the (zero) stripe coverage
  std::vector<Octave> octaves_;
  // The same octaves' lattice transform broadcast to the lanes once, not per sample.
  struct LaneOctave {
    simd::Float4 a, b, offset_u, offset_v, amplitude;
  };
  std::vector<LaneOctave> lane_octaves_;

  const float* lattice_;  // kLatticeSize^2 values in [0, 1], tiled; shared by all textures
  const float* padded_lattice_;  // the same, with a wrapped extra row and column (lane path)
};

}  // namespace deckloc::sim
