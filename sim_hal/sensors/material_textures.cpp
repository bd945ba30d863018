#include "sim_hal/sensors/material_textures.hpp"

#include <algorithm>
#include <cmath>

#include "sim_hal/synthetic/simd_lanes.hpp"
#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim {

namespace {

// Largest swing of the noise per unit of (relative) texture_contrast; see the header.
constexpr double kContrastToSwing = 2.5;
constexpr double kBrightestDeckPerAlbedo = 1.6;  // the deck's albedo is capped at this x mean
constexpr double kTyreStretch = 8.0;  // tyre marks are this much longer along x than across
constexpr double kMinFootprintM = 1e-9;  // below this a footprint is a point sample
constexpr double kLaneIntegerLimit = 1073741824.0;  // 2^30: simd::nearest_integer is exact below
constexpr std::uint64_t kStainStream = 0x57A1u, kTyreStream = 0x7F2Eu,
                        kGrainStream = 0x62A1u;

bool same_optics(const SurfaceMaterial& a, const SurfaceMaterial& b) {
  return a.kind == b.kind && a.albedo == b.albedo && a.texture_contrast == b.texture_contrast &&
         a.texture_scale_m == b.texture_scale_m && a.specular == b.specular &&
         a.reflectivity == b.reflectivity && a.name == b.name;
}

TextureOptions texture_options(const SurfaceMaterial& m, const MaterialTextureConfig& config) {
  TextureOptions options;
  options.mean_albedo = m.albedo;
  // At most the albedo itself: the texture then spans [0, 2 albedo] and never clips to black.
  options.noise_amplitude =
      std::min(1.0, kContrastToSwing * std::clamp(m.texture_contrast, 0.f, 1.f)) * m.albedo;
  options.coarsest_cell_m = m.texture_scale_m;
  options.octaves = config.octaves;
  options.persistence = config.persistence;
  options.stripe_period_u_m = 0.0;  // paint lines are geometry in the world, not texture
  options.stripe_period_v_m = 0.0;
  return options;
}

// The integer nearest x (halves away from zero do not matter here). std::round is a library call
// on baseline x86-64, and texture coordinates are far inside long long's range.
double nearest_integer(double x) {
  return static_cast<double>(static_cast<long long>(x >= 0.0 ? x + 0.5 : x - 0.5));
}

// A [0, 1] band-limited noise of mean 0.5 with a few coarse octaves: the wear layers.
TextureOptions wear_options(double cell_m, int octaves, double persistence = 0.6) {
  TextureOptions options;
  options.mean_albedo = 0.5;
  options.noise_amplitude = 0.5;
  options.coarsest_cell_m = cell_m;
  options.octaves = octaves;
  options.persistence = persistence;
  options.stripe_period_u_m = 0.0;
  options.stripe_period_v_m = 0.0;
  return options;
}

// Symmetric contrast stretch of a mean-0.5 noise to [-1, 1]: blotches with soft edges. Odd about
// 0.5, so a layer whose octaves have faded to 0.5 contributes 0.
constexpr double kBlotchGain = 4.0;  // |n - 0.5| >= 1 / kBlotchGain saturates
double blotch(double n) {
  const double x = std::clamp((n - 0.5) * kBlotchGain, -1.0, 1.0);
  return x * (1.5 - 0.5 * x * x);                            // smooth, odd, +-1 at +-1
}

}  // namespace

void MaterialTextures::update(const std::vector<SurfaceMaterial>& materials) {
  const bool unchanged =
      materials.size() == materials_.size() &&
      std::equal(materials.begin(), materials.end(), materials_.begin(), same_optics);
  if (unchanged) return;
  materials_ = materials;
  textures_.clear();
  stains_.clear();
  tyres_.clear();
  grains_.clear();
  textures_.reserve(materials.size());
  stains_.reserve(materials.size());
  tyres_.reserve(materials.size());
  grains_.reserve(materials.size());
  for (std::size_t i = 0; i < materials.size(); ++i) {
    const std::uint64_t seed = derive_seed(config_.seed, i);
    textures_.emplace_back(texture_options(materials[i], config_), seed);
    stains_.emplace_back(wear_options(config_.wear.stain_cell_m, 2), derive_seed(seed, kStainStream));
    tyres_.emplace_back(wear_options(config_.wear.tyre_cell_m, 2), derive_seed(seed, kTyreStream));
    grains_.emplace_back(wear_options(config_.wear.grain_cell_m, 3, 0.8), derive_seed(seed, kGrainStream));
  }
}

CoarseAlbedo CoarseAlbedo::bilinear(const CoarseAlbedo& c00, const CoarseAlbedo& c10,
                                   const CoarseAlbedo& c01, const CoarseAlbedo& c11, float tx,
                                   float ty) {
  CoarseAlbedo out;
  for (std::size_t i = 0; i < out.values.size(); ++i) {
    const float top = c00.values[i] + tx * (c10.values[i] - c00.values[i]);
    const float bottom = c01.values[i] + tx * (c11.values[i] - c01.values[i]);
    out.values[i] = top + ty * (bottom - top);
  }
  return out;
}

// The deck's wear layers multiply its albedo; each factor tends to 1 on average, and exactly to 1
// when the footprint exceeds the layer's detail.
double MaterialTextures::stain_factor(std::size_t i, const Eigen::Vector2d& uv,
                                      double footprint_m) const {
  const TextureFootprint f = TextureFootprint::round(footprint_m);
  return 1.0 + config_.wear.stain_strength * blotch(stains_[i].albedo(uv.x(), uv.y(), f));
}

// Streaks along x: the lattice is stretched by evaluating at u / kTyreStretch; the footprint in
// the stretched coordinates is at most the true one, so passing it filters conservatively. Tyre
// marks only darken, so where they are resolved the deck averages a few per cent darker than far
// away, where they have faded out: small next to the lighting's range.
double MaterialTextures::tyre_factor(std::size_t i, const Eigen::Vector2d& uv,
                                     double footprint_m) const {
  const TextureFootprint f = TextureFootprint::round(footprint_m);
  const double tyre = std::max(0.0, blotch(tyres_[i].albedo(uv.x() / kTyreStretch, uv.y(), f)));
  return 1.0 - config_.wear.tyre_strength * tyre;
}

double MaterialTextures::grain_factor(std::size_t i, const Eigen::Vector2d& uv,
                                      double footprint_m) const {
  const TextureFootprint f = TextureFootprint::round(footprint_m);
  return 1.0 + config_.wear.grain_strength * blotch(grains_[i].albedo(uv.x(), uv.y(), f));
}

double MaterialTextures::albedo(std::uint16_t material, const Eigen::Vector2d& uv,
                                double footprint_m) const {
  return albedo(material, uv, SurfaceFootprint::round(footprint_m), AlbedoSplit{}, CoarseAlbedo{});
}

// The fitting nearest uv is taken as a square of side 2 h with the footprint's axes, and the
// footprint as a box major x minor: the covered fraction is then the product of two interval
// overlaps - an exact box filter of that square, continuous in uv, so the fittings never alias.
double MaterialTextures::fitting_coverage(const Eigen::Vector2d& uv,
                                          const SurfaceFootprint& footprint) const {
  const double pitch = config_.wear.fitting_pitch_m;
  if (pitch <= 0.0) return 0.0;
  const double h = config_.wear.fitting_half_size_m;
  const Eigen::Vector2d d(uv.x() - pitch * nearest_integer(uv.x() / pitch),
                          uv.y() - pitch * nearest_integer(uv.y() / pitch));
  // Most samples are nowhere near a fitting: the footprint reaches major / 2 at most.
  const double reach = h + 0.5 * footprint.major_m;
  if (std::abs(d.x()) > reach || std::abs(d.y()) > reach) return 0.0;
  const double direction_norm = footprint.major_direction_uv.norm();
  const Eigen::Vector2d a = direction_norm > 0.0 ? Eigen::Vector2d(footprint.major_direction_uv / direction_norm)
                                                 : Eigen::Vector2d::UnitX();
  const double along = d.dot(a), across = d.x() * a.y() - d.y() * a.x();
  // Fraction of [x - w/2, x + w/2] inside [-h, h]; a point sample for a vanishing w.
  const auto overlap = [h](double x, double w) {
    if (w < kMinFootprintM) return std::abs(x) <= h ? 1.0 : 0.0;
    return std::max(0.0, std::min(x + 0.5 * w, h) - std::max(x - 0.5 * w, -h)) / w;
  };
  return overlap(along, footprint.major_m) * overlap(across, footprint.minor_m);
}

AlbedoSplit MaterialTextures::split(std::uint16_t material, double min_cell_m) const {
  AlbedoSplit split;
  const SurfaceMaterial& m = materials_[material];
  if (m.texture_contrast <= 0.f) return split;
  split.base_octaves = textures_[material].octaves_coarser_than(min_cell_m);
  if (m.kind != SurfaceKind::kDeck) return split;
  // The blotch stretch steepens a wear layer kBlotchGain times: its edges are that much finer
  // than its cells.
  const auto whole = [min_cell_m](const ProceduralTexture& t) {
    return t.octaves_coarser_than(kBlotchGain * min_cell_m) == t.octave_count();
  };
  split.stain = whole(stains_[material]);
  split.tyre = whole(tyres_[material]);
  split.grain = whole(grains_[material]);
  return split;
}

CoarseAlbedo MaterialTextures::coarse(std::uint16_t material, const Eigen::Vector2d& uv,
                                      const AlbedoSplit& split) const {
  // Footprint 0: coarse parts are far coarser than any footprint they are used with.
  CoarseAlbedo c;
  if (split.base_octaves > 0) {
    c.values[0] = static_cast<float>(textures_[material].coarse_noise(uv.x(), uv.y(), split.base_octaves));
  }
  if (split.stain) c.values[1] = static_cast<float>(stain_factor(material, uv, 0.0));
  if (split.tyre) c.values[2] = static_cast<float>(tyre_factor(material, uv, 0.0));
  if (split.grain) c.values[3] = static_cast<float>(grain_factor(material, uv, 0.0));
  return c;
}

double MaterialTextures::albedo(std::uint16_t material, const Eigen::Vector2d& uv,
                                const SurfaceFootprint& footprint, const AlbedoSplit& split,
                                const CoarseAlbedo& coarse) const {
  const double footprint_m = footprint.major_m;
  const SurfaceMaterial& m = materials_[material];
  if (m.texture_contrast <= 0.f) return m.albedo;
  const double base = textures_[material].albedo(uv.x(), uv.y(), TextureFootprint::round(footprint_m),
                                                 split.base_octaves, coarse.values[0]);
  if (m.kind != SurfaceKind::kDeck) return base;
  const double stain = split.stain ? coarse.values[1] : stain_factor(material, uv, footprint_m);
  const double tyre = split.tyre ? coarse.values[2] : tyre_factor(material, uv, footprint_m);
  const double grain = split.grain ? coarse.values[3] : grain_factor(material, uv, footprint_m);
  const double fitting = 1.0 - config_.wear.fitting_darkening * fitting_coverage(uv, footprint);
  // Worn, salted patches lighten the deck, but no patch of it becomes paint-white.
  return std::clamp(base * stain * tyre * grain * fitting, 0.0,
                    std::min(1.0, kBrightestDeckPerAlbedo * m.albedo));
}

simd::Double4 MaterialTextures::albedo_lanes(std::uint16_t material, const simd::Double4& uv_u,
                                             const simd::Double4& uv_v, const FootprintLanes& footprint,
                                             const AlbedoSplit& split, const Lanes<CoarseAlbedo>& coarse) const {
  const SurfaceMaterial& m = materials_[material];
  if (m.texture_contrast <= 0.f) return simd::Double4::all(m.albedo);
  // The same float coordinates and footprints the scalar path derives per sample.
  const simd::Float4 u = simd::narrow(uv_u), v = simd::narrow(uv_v);
  const simd::Float4 u_tyre = simd::narrow(uv_u / kTyreStretch);
  const simd::Float4 coarse_noise = {coarse[0].values[0], coarse[1].values[0], coarse[2].values[0], coarse[3].values[0]};
  const ProceduralTexture::LaneFootprint lane_footprint(footprint.major_m);  // shared by all layers
  using simd::Double4;
  const ProceduralTexture& texture = textures_[material];
  Double4 albedo;
  if (texture.has_stripes()) {
    albedo = texture.albedo_lanes(u, v, lane_footprint, split.base_octaves, coarse_noise);
  } else {  // ProceduralTexture::albedo_lanes() without the stripes, inline; clamp as std::clamp
    const TextureOptions& o = texture.options();
    const simd::Float4 fine = texture.fine_noise_lanes(u, v, lane_footprint, split.base_octaves);
    albedo = simd::min(simd::max(o.mean_albedo + o.noise_amplitude * (simd::widen(coarse_noise) + simd::widen(fine)), 0.0), 1.0);
  }
  if (m.kind != SurfaceKind::kDeck) return albedo;
  // A wear layer's factor per lane: interpolated, or from its texture's albedo (mean + amplitude x
  // noise sum, clamped, as ProceduralTexture::albedo() gives it) through the blotch, as
  // stain_factor() and the others compute it.
  const DeckWearConfig& wear = config_.wear;
  const auto blotch_lanes = [&](const ProceduralTexture& layer, const simd::Float4& u_layer) {
    const TextureOptions& o = layer.options();
    const simd::Float4 fine = layer.fine_noise_lanes(u_layer, v, lane_footprint, 0);
    const Double4 n = simd::min(simd::max(o.mean_albedo + o.noise_amplitude * simd::widen(fine), 0.0), 1.0);
    const Double4 x = simd::min(simd::max((n - 0.5) * kBlotchGain, -1.0), 1.0);
    return x * (1.5 - 0.5 * x * x);  // blotch()
  };
  const auto coarse_lanes = [&](std::size_t slot) {
    return Double4{simd::Double2{coarse[0].values[slot], coarse[1].values[slot]},
                   simd::Double2{coarse[2].values[slot], coarse[3].values[slot]}};
  };
  const Double4 stain = split.stain ? coarse_lanes(1) : 1.0 + wear.stain_strength * blotch_lanes(stains_[material], u);
  const Double4 tyre = split.tyre ? coarse_lanes(2)
                                  : 1.0 - wear.tyre_strength * simd::max(blotch_lanes(tyres_[material], u_tyre), 0.0);
  const Double4 grain = split.grain ? coarse_lanes(3) : 1.0 + wear.grain_strength * blotch_lanes(grains_[material], u);
  // fitting_coverage()'s early out for the four lanes at once: most samples are nowhere near a
  // fitting, and their factor is exactly 1 (1 - darkening x 0).
  const double pitch = wear.fitting_pitch_m;
  bool near_fitting[kLanes] = {false, false, false, false};
  if (pitch > 0.0) {
    const Double4 qu = uv_u / pitch, qv = uv_v / pitch;
    const Double4 dx = uv_u - pitch * simd::nearest_integer(qu);
    const Double4 dy = uv_v - pitch * simd::nearest_integer(qv);
    const Double4 reach = wear.fitting_half_size_m + 0.5 * footprint.major_m;
    for (int k = 0; k < kLanes; ++k) {
      // Beyond the lanes' 32-bit rounding the scalar function decides.
      const bool in_lane_range = std::abs(qu[k]) < kLaneIntegerLimit && std::abs(qv[k]) < kLaneIntegerLimit;
      near_fitting[k] = !in_lane_range || !(std::abs(dx[k]) > reach[k] || std::abs(dy[k]) > reach[k]);
    }
  }
  const auto fitting = [&](int k) {
    if (!near_fitting[k]) return 1.0;
    const SurfaceFootprint f{footprint.major_m[k], footprint.minor_m[k], {footprint.major_u[k], footprint.major_v[k]}};
    return 1.0 - wear.fitting_darkening * fitting_coverage({uv_u[k], uv_v[k]}, f);
  };
  const Double4 fittings = {simd::Double2{fitting(0), fitting(1)}, simd::Double2{fitting(2), fitting(3)}};
  const double brightest = std::min(1.0, kBrightestDeckPerAlbedo * m.albedo);
  return simd::min(simd::max(albedo * stain * tyre * grain * fittings, 0.0), brightest);
}

}  // namespace deckloc::sim
