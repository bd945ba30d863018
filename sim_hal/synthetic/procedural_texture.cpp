#include "sim_hal/synthetic/procedural_texture.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sim_hal/synthetic/simd_lanes.hpp"
#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim {

namespace {

constexpr int kLatticeBits = 8;
constexpr int kLatticeSize = 1 << kLatticeBits;  // 256 x 256 floats: 256 KiB, stays in L2
constexpr int kLatticeMask = kLatticeSize - 1;
constexpr std::uint64_t kLatticeSeed = 0x1A77u;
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
float smooth_weight(float t) { return t * t * (3.f - 2.f * t); }

double smoothstep(double edge0, double edge1, double x) {
  return smooth_weight(std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0));
}

// Integral over [0, x] of a square wave that is 1 on [k P, k P + w) and 0 elsewhere.
double stripe_integral(double x, double period, double inv_period, double width) {
  const double cycles = fast_floor(x * inv_period);
  return cycles * width + std::min(x - cycles * period, width);
}

// One lattice of random values shared by every texture and octave. Each octave samples it through
// its own rotation and offset (drawn from the texture's seed), which decorrelates the textures as
// well as separate lattices would; one table instead of one per texture keeps the renderer's
// lattice reads in the L2 cache (measured: a lattice per texture and wear layer made texture
// lookups the renderer's largest cost through cache misses).
const std::vector<float>& shared_lattice() {
  static const std::vector<float> lattice = [] {
    std::vector<float> values(static_cast<std::size_t>(kLatticeSize) * kLatticeSize);
    SplitMix64 rng(kLatticeSeed);
    for (float& value : values) value = static_cast<float>(rng.uniform());
    return values;
  }();
  return lattice;
}

// The shared lattice again with its first row and column repeated after its last (257 x 257), in
// rows of kPaddedStride floats: a sample's four lattice values are then two pairs of neighbours
// in memory without wrapping, read two 16-byte loads (two floats of each are not used; the table
// ends with kPaddedTail spare floats so the last row's reads stay inside it). The stride is a sum
// of two powers of two so a row offset costs two shifts and an add in a SIMD lane.
constexpr int kPaddedStride = kLatticeSize + 4;
constexpr int kPaddedRows = kLatticeSize + 1;
constexpr int kPaddedTail = 4;
static_assert(kPaddedStride == (1 << kLatticeBits) + (1 << 2), "row offset = (iy << 8) + (iy << 2)");
const std::vector<float>& padded_lattice() {
  static const std::vector<float> padded = [] {
    const std::vector<float>& lattice = shared_lattice();
    std::vector<float> values(static_cast<std::size_t>(kPaddedStride) * kPaddedRows + kPaddedTail, 0.f);
    for (int y = 0; y < kPaddedRows; ++y) {
      for (int x = 0; x <= kLatticeSize; ++x) {
        values[static_cast<std::size_t>(y * kPaddedStride + x)] =
            lattice[static_cast<std::size_t>(((y & kLatticeMask) << kLatticeBits) + (x & kLatticeMask))];
      }
    }
    return values;
  }();
  return padded;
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
      has_stripes_((stripes_u_.period > 0.0 || stripes_v_.period > 0.0) && options.stripe_width_m > 0.0),
      lattice_(shared_lattice().data()),
      padded_lattice_(padded_lattice().data()) {
  SplitMix64 rng(seed);
  double amplitude = 1.0, amplitude_sum = 0.0, cell = options.coarsest_cell_m;
  for (int i = 0; i < options.octaves; ++i) {
    const double angle = rng.uniform(0.0, kTwoPi);
    octaves_.push_back({static_cast<float>(cell), static_cast<float>(amplitude),
                        static_cast<float>(std::cos(angle) / cell),
                        static_cast<float>(std::sin(angle) / cell),
                        static_cast<float>(rng.uniform(0.0, kLatticeSize)),
                        static_cast<float>(rng.uniform(0.0, kLatticeSize))});
    amplitude_sum += amplitude;
    amplitude *= options.persistence;
    cell *= 0.5;
  }
  for (Octave& octave : octaves_) octave.amplitude = static_cast<float>(octave.amplitude / amplitude_sum);
  for (const Octave& o : octaves_) {
    const auto all = [](float x) { return simd::Float4{x, x, x, x}; };
    lane_octaves_.push_back({all(o.a), all(o.b), all(o.offset_u), all(o.offset_v), all(o.amplitude)});
  }
}


// Smoothly interpolated lattice noise in [0, 1] for one octave. The lattice tiles every 256
// cells, so the coordinates are wrapped into one tile in float without losing precision.
// (A four-octave SSE-width vector version measured slower: without a hardware gather the 16
// lattice reads per group cost more than the vectorised arithmetic saves.)
inline float ProceduralTexture::value_noise(const Octave& octave, float u, float v) const {
  const float x = octave.a * u - octave.b * v + octave.offset_u;
  const float y = octave.b * u + octave.a * v + octave.offset_v;
  // Truncation toward zero, corrected to floor (no library call).
  const int tx = static_cast<int>(x), ty = static_cast<int>(y);
  const int fx = tx - (static_cast<float>(tx) > x), fy = ty - (static_cast<float>(ty) > y);
  const float sx = smooth_weight(x - static_cast<float>(fx));
  const float sy = smooth_weight(y - static_cast<float>(fy));
  const int ix = fx & kLatticeMask, iy = fy & kLatticeMask;
  const int ix1 = (ix + 1) & kLatticeMask, iy1 = (iy + 1) & kLatticeMask;
  const float* row0 = lattice_ + (iy << kLatticeBits);
  const float* row1 = lattice_ + (iy1 << kLatticeBits);
  const float top = row0[ix] + sx * (row0[ix1] - row0[ix]);
  const float bottom = row1[ix] + sx * (row1[ix1] - row1[ix]);
  return top + sy * (bottom - top);
}

// Sum of the octaves [first, end) the footprint resolves, in [-1, 1] for the whole range. Cells
// halve from octave to octave, so the octaves kept whole come first, then at most one fading
// one, then none: the loop stops at the first octave finer than the footprint.
double ProceduralTexture::noise(double u, double v, double footprint_m, int first, int end) const {
  // Metres to float: texture coordinates on a 330 m deck keep ~30 um resolution.
  const float fu = static_cast<float>(u), fv = static_cast<float>(v);
  const float per_footprint = static_cast<float>(1.0 / std::max(footprint_m, kMinFilterWidthM));
  float sum = 0.f;
  for (int i = first; i < end; ++i) {
    const Octave& octave = octaves_[static_cast<std::size_t>(i)];
    const float cells_per_footprint = octave.cell_m * per_footprint;
    if (cells_per_footprint <= static_cast<float>(kDropCellsPerFootprint)) break;
    const float term = octave.amplitude * (2.f * value_noise(octave, fu, fv) - 1.f);
    if (cells_per_footprint >= static_cast<float>(kKeepCellsPerFootprint)) {
      sum += term;
      continue;
    }
    sum += static_cast<float>(
               smoothstep(kDropCellsPerFootprint, kKeepCellsPerFootprint, cells_per_footprint)) *
           term;
    break;
  }
  return sum;
}

int ProceduralTexture::octaves_coarser_than(double cell_m) const {
  int count = 0;
  while (count < octave_count() && octaves_[static_cast<std::size_t>(count)].cell_m >= cell_m) ++count;
  return count;
}

double ProceduralTexture::coarse_noise(double u, double v, int coarse_octaves) const {
  // Coarse octaves are whole at any footprint that lets them be interpolated (see the header).
  return noise(u, v, 0.0, 0, coarse_octaves);
}

double ProceduralTexture::stripe_coverage(double u, double v,
                                          const TextureFootprint& footprint) const {
  const double across_u = stripes_u_.coverage(u, footprint.along_u_m);
  const double across_v = stripes_v_.coverage(v, footprint.along_v_m);
  return 1.0 - (1.0 - across_u) * (1.0 - across_v);
}

double ProceduralTexture::albedo(double u, double v, const TextureFootprint& footprint) const {
  return albedo(u, v, footprint, 0, 0.0);
}

double ProceduralTexture::albedo(double u, double v, const TextureFootprint& footprint,
                                 int coarse_octaves, double coarse_noise) const {
  const double fine = noise(u, v, footprint.isotropic_m, coarse_octaves, octave_count());
  const double base = options_.mean_albedo + options_.noise_amplitude * (coarse_noise + fine);
  if (!has_stripes_) return std::clamp(base, 0.0, 1.0);
  const double coverage = stripe_coverage(u, v, footprint);
  return std::clamp(base + coverage * (options_.stripe_albedo - base), 0.0, 1.0);
}

}  // namespace deckloc::sim

namespace deckloc::sim {

namespace {
// Every lane of the SIMD path equals value_noise() bit for bit (see simd_lanes.hpp).
using simd::Double4;
using simd::Float4;
using simd::Int4;

Float4 smooth_weight4(Float4 t) { return t * t * (3.f - 2.f * t); }
}  // namespace

ProceduralTexture::LaneFootprint::LaneFootprint(const simd::Double4& footprint)
    : footprint_m(footprint),
      per_footprint(simd::narrow(1.0 / simd::max(footprint, kMinFilterWidthM))) {
  // Float products are monotonic: the lane with the smallest footprint keeps octaves longest, the
  // one with the largest drops them first.
  most_per_footprint = std::max(std::max(per_footprint[0], per_footprint[1]), std::max(per_footprint[2], per_footprint[3]));
  least_per_footprint = std::min(std::min(per_footprint[0], per_footprint[1]), std::min(per_footprint[2], per_footprint[3]));
}

simd::Float4 ProceduralTexture::fine_noise_lanes(const simd::Float4& u, const simd::Float4& v,
                                                 const LaneFootprint& footprint, int first) const {
  const Float4 per_footprint = footprint.per_footprint;
  const float most_per_footprint = footprint.most_per_footprint;
  Float4 sum = {0.f, 0.f, 0.f, 0.f};
  const int end = octave_count();
  for (int i = first; i < end; ++i) {
    const Octave& octave = octaves_[static_cast<std::size_t>(i)];
    if (octave.cell_m * most_per_footprint <= static_cast<float>(kDropCellsPerFootprint)) break;
    // Whole in every lane (the common case): weight 1, and weight * term would be term exactly.
    const bool whole = octave.cell_m * footprint.least_per_footprint >= static_cast<float>(kKeepCellsPerFootprint);
    Float4 weight = {1.f, 1.f, 1.f, 1.f};
    if (!whole) {
    const Float4 cells_per_footprint = octave.cell_m * per_footprint;
    // Per lane the band-limit weight of noise(), in double as there: smoothstep(kDrop, kKeep, c),
    // exactly 0 at or below kDrop and 1 at or above kKeep. Cells halve per octave and
    // kKeep = 2 kDrop, so a lane's octaves after its fading one all weigh 0, as noise()'s break gives.
    // The clamp to [kDrop, kKeep] is exact in float (and cheaper there than in double lanes).
    Float4 c = cells_per_footprint;
    c = c < static_cast<float>(kDropCellsPerFootprint) ? static_cast<float>(kDropCellsPerFootprint) : c;
    c = c > static_cast<float>(kKeepCellsPerFootprint) ? static_cast<float>(kKeepCellsPerFootprint) : c;
    const Double4 t = (simd::widen(c) - kDropCellsPerFootprint) / (kKeepCellsPerFootprint - kDropCellsPerFootprint);
    weight = simd::narrow(t * t * (3.0 - 2.0 * t));
    }
    // value_noise() for the four lanes.
    const LaneOctave& lanes = lane_octaves_[static_cast<std::size_t>(i)];
    const Float4 x = lanes.a * u - lanes.b * v + lanes.offset_u;
    const Float4 y = lanes.b * u + lanes.a * v + lanes.offset_v;
    const Int4 tx = __builtin_convertvector(x, Int4), ty = __builtin_convertvector(y, Int4);
    // A true comparison is -1: adding it corrects truncation to floor.
    const Int4 fx = tx + (__builtin_convertvector(tx, Float4) > x);
    const Int4 fy = ty + (__builtin_convertvector(ty, Float4) > y);
    const Float4 sx = smooth_weight4(x - __builtin_convertvector(fx, Float4));
    const Float4 sy = smooth_weight4(y - __builtin_convertvector(fy, Float4));
    const Int4 ix = fx & kLatticeMask, iy = fy & kLatticeMask;
    const Int4 offset = (iy << kLatticeBits) + (iy << 2) + ix;  // iy kPaddedStride + ix
    // No hardware gather on the baseline: per lane one load of the pair (ix, ix + 1) in row iy
    // and one in row iy + 1, then transposed into the four corner vectors.
    Float4 row0[kLanes], row1[kLanes];
    for (int k = 0; k < kLanes; ++k) {
      std::memcpy(&row0[k], padded_lattice_ + offset[k], sizeof(Float4));
      std::memcpy(&row1[k], padded_lattice_ + offset[k] + kPaddedStride, sizeof(Float4));
    }
    const Float4 a01 = __builtin_shufflevector(row0[0], row0[1], 0, 1, 4, 5);
    const Float4 a23 = __builtin_shufflevector(row0[2], row0[3], 0, 1, 4, 5);
    const Float4 b01 = __builtin_shufflevector(row1[0], row1[1], 0, 1, 4, 5);
    const Float4 b23 = __builtin_shufflevector(row1[2], row1[3], 0, 1, 4, 5);
    const Float4 l00 = __builtin_shufflevector(a01, a23, 0, 2, 4, 6);
    const Float4 l10 = __builtin_shufflevector(a01, a23, 1, 3, 5, 7);
    const Float4 l01 = __builtin_shufflevector(b01, b23, 0, 2, 4, 6);
    const Float4 l11 = __builtin_shufflevector(b01, b23, 1, 3, 5, 7);
    const Float4 top = l00 + sx * (l10 - l00);
    const Float4 bottom = l01 + sx * (l11 - l01);
    const Float4 n = top + sy * (bottom - top);
    const Float4 term = lanes.amplitude * (2.f * n - 1.f);
    sum += whole ? term : weight * term;
  }
  return sum;
}

simd::Double4 ProceduralTexture::albedo_lanes(const simd::Float4& u, const simd::Float4& v,
                                              const LaneFootprint& footprint, int coarse_octaves,
                                              const simd::Float4& coarse_noise) const {
  if (has_stripes_) {  // not used by the renderer's materials: the scalar path per lane
    double out[kLanes];
    for (int k = 0; k < kLanes; ++k) {
      out[k] = albedo(u[k], v[k], TextureFootprint::round(footprint.footprint_m[k]), coarse_octaves, coarse_noise[k]);
    }
    return {simd::Double2{out[0], out[1]}, simd::Double2{out[2], out[3]}};
  }
  const Float4 fine = fine_noise_lanes(u, v, footprint, coarse_octaves);
  // As albedo(): mean + amplitude (coarse + fine) in double, clamped as std::clamp does.
  const simd::Double4 base =
      options_.mean_albedo + options_.noise_amplitude * (simd::widen(coarse_noise) + simd::widen(fine));
  return simd::min(simd::max(base, 0.0), 1.0);
}

}  // namespace deckloc::sim
