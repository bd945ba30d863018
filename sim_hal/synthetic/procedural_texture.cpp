#include "sim_hal/synthetic/procedural_texture.hpp"

#include <algorithm>
#include <cmath>

#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim {

namespace {

constexpr int kLatticeBits = 8;
constexpr int kLatticeSize = 1 << kLatticeBits;  // 256 x 256 values: 512 KiB, stays in cache
constexpr int kLatticeMask = kLatticeSize - 1;
constexpr double kTwoPi = 6.283185307179586;
// Band limit. Interpolated lattice noise carries wavelengths down to about two cells; a footprint
// f resolves wavelengths down to 2 f. An octave is kept whole when its cell is at least
// kKeepCellsPerFootprint footprints and removed (replaced by its mean) at kDropCellsPerFootprint.
constexpr double kDropCellsPerFootprint = 1.0;
constexpr double kKeepCellsPerFootprint = 2.0;
// Below this footprint the stripes are point-sampled (the box filter would divide by ~0).
constexpr double kMinFilterWidthM = 1e-6;

// std::floor is a library call on baseline x86-64; texture coordinates are far inside its range.
double fast_floor(double x) {
  const double truncated = static_cast<double>(static_cast<long long>(x));
  return truncated > x ? truncated - 1.0 : truncated;
}

// The cubic fade t^2 (3 - 2t) for t already in [0, 1]: C1-continuous interpolation weights.
double smooth_weight(double t) { return t * t * (3.0 - 2.0 * t); }

double smoothstep(double edge0, double edge1, double x) {
  return smooth_weight(std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0));
}

// Integral over [0, x] of a square wave that is 1 on [k P, k P + w) and 0 elsewhere.
double stripe_integral(double x, double period, double inv_period, double width) {
  const double cycles = fast_floor(x * inv_period);
  return cycles * width + std::min(x - cycles * period, width);
}

}  // namespace

ProceduralTexture::StripeFamily ProceduralTexture::StripeFamily::make(double period, double width) {
  return {period, period > 0.0 ? 1.0 / period : 0.0, width};
}

// Fraction of [x - f/2, x + f/2] covered by one stripe family: an exact box filter of the square
// wave, so stripes never alias however small they appear.
double ProceduralTexture::StripeFamily::coverage(double x, double filter_width) const {
  if (period <= 0.0 || width <= 0.0) return 0.0;
  if (filter_width < kMinFilterWidthM) return x - period * fast_floor(x * inv_period) < width;
  const double h = 0.5 * filter_width;
  return (stripe_integral(x + h, period, inv_period, width) -
          stripe_integral(x - h, period, inv_period, width)) /
         filter_width;
}

ProceduralTexture::ProceduralTexture(const TextureOptions& options, std::uint64_t seed)
    : options_(options),
      stripes_u_(StripeFamily::make(options.stripe_period_u_m, options.stripe_width_m)),
      stripes_v_(StripeFamily::make(options.stripe_period_v_m, options.stripe_width_m)),
      lattice_(static_cast<std::size_t>(kLatticeSize) * kLatticeSize) {
  SplitMix64 rng(seed);
  for (double& value : lattice_) value = rng.uniform();
  double amplitude = 1.0, amplitude_sum = 0.0, cell = options.coarsest_cell_m;
  for (int i = 0; i < options.octaves; ++i) {
    const double angle = rng.uniform(0.0, kTwoPi);
    octaves_.push_back({cell, amplitude, std::cos(angle) / cell, std::sin(angle) / cell,
                        rng.uniform(0.0, kLatticeSize), rng.uniform(0.0, kLatticeSize)});
    amplitude_sum += amplitude;
    amplitude *= options.persistence;
    cell *= 0.5;
  }
  for (Octave& octave : octaves_) octave.amplitude /= amplitude_sum;
}

// Smoothly interpolated lattice noise in [0, 1] for one octave.
inline double ProceduralTexture::value_noise(const Octave& octave, double u, double v) const {
  const double x = octave.a * u - octave.b * v + octave.offset_u;
  const double y = octave.b * u + octave.a * v + octave.offset_v;
  const double x0 = fast_floor(x), y0 = fast_floor(y);
  const double sx = smooth_weight(x - x0), sy = smooth_weight(y - y0);
  const int ix = static_cast<int>(static_cast<long long>(x0) & kLatticeMask);
  const int iy = static_cast<int>(static_cast<long long>(y0) & kLatticeMask);
  const int ix1 = (ix + 1) & kLatticeMask, iy1 = (iy + 1) & kLatticeMask;
  const double* row0 = lattice_.data() + (iy << kLatticeBits);
  const double* row1 = lattice_.data() + (iy1 << kLatticeBits);
  const double top = row0[ix] + sx * (row0[ix1] - row0[ix]);
  const double bottom = row1[ix] + sx * (row1[ix1] - row1[ix]);
  return top + sy * (bottom - top);
}

// Sum of the octaves the footprint resolves, in [-1, 1]. Cells halve from octave to octave, so
// the octaves kept whole come first, then at most one fading one, then none.
double ProceduralTexture::noise(double u, double v, double footprint_m) const {
  double sum = 0.0;
  const double per_footprint = 1.0 / std::max(footprint_m, kMinFilterWidthM);
  for (const Octave& octave : octaves_) {
    const double cells_per_footprint = octave.cell_m * per_footprint;
    if (cells_per_footprint <= kDropCellsPerFootprint) break;
    const double term = octave.amplitude * (2.0 * value_noise(octave, u, v) - 1.0);
    if (cells_per_footprint >= kKeepCellsPerFootprint) {
      sum += term;
      continue;
    }
    sum += smoothstep(kDropCellsPerFootprint, kKeepCellsPerFootprint, cells_per_footprint) * term;
    break;
  }
  return sum;
}

double ProceduralTexture::stripe_coverage(double u, double v,
                                          const TextureFootprint& footprint) const {
  const double across_u = stripes_u_.coverage(u, footprint.along_u_m);
  const double across_v = stripes_v_.coverage(v, footprint.along_v_m);
  return 1.0 - (1.0 - across_u) * (1.0 - across_v);
}

double ProceduralTexture::albedo(double u, double v, const TextureFootprint& footprint) const {
  const double base =
      options_.mean_albedo + options_.noise_amplitude * noise(u, v, footprint.isotropic_m);
  const double coverage = stripe_coverage(u, v, footprint);
  return std::clamp(base + coverage * (options_.stripe_albedo - base), 0.0, 1.0);
}

}  // namespace deckloc::sim
