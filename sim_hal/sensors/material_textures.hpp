#pragma once
// One band-limited procedural texture per world material (sim_hal/synthetic/procedural_texture),
// so the renderer shows the non-skid grain, paint wear and water pattern without aliasing.
//
// A material's texture has mean `albedo` and its largest swing is min(1, 2.5 texture_contrast)
// albedo (the contrast is relative, so a dark deck scales with its albedo and never clips to
// black; the octave sum's standard deviation is ~0.13 of its largest swing), with its coarsest wavelength texture_scale_m and
// `octaves` finer ones. Sampled with the footprint of a pixel on the surface, finer octaves fade
// to their mean instead of aliasing into false corners.
//
// The deck (kind deck) also shows wear at metre scale: lighter scuffed/salt-stained blotches and
// darker oil stains (isotropic, 2..4 m), and tyre marks (streaks ~8x longer along the deck's x,
// the landing and taxi direction), and the non-skid aggregate shows as light and dark specks at
// centimetre scale. They multiply the albedo, are band-limited the same way (faded
// to their mean once the footprint reaches their finest scale) and average to 1. Flush tie-down
// fittings, dark squares in a regular grid, give the bare deck corners at mid range.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim_hal/synthetic/procedural_texture.hpp"
#include "sim_hal/world/deck_world.hpp"

namespace deckloc::sim {

struct DeckWearConfig {
  double stain_cell_m = 4.0;     // coarsest stain blotch scale (2 octaves: 4 m, 2 m)
  double stain_strength = 0.45;  // albedo x (1 +- this) in the lightest / darkest blotches
  double tyre_cell_m = 1.5;      // tyre-mark streak width scale (length x kTyreStretch)
  double tyre_strength = 0.35;   // albedo x (1 - this) in the darkest marks
  double grain_cell_m = 0.08;    // non-skid aggregate specks (3 octaves: 8, 4, 2 cm)
  double grain_strength = 0.7;   // albedo x (1 +- this) in the lightest / darkest specks
  // Flush tie-down fittings (pad eyes): small dark recesses in a regular grid over the whole deck,
  // the deck's own corners at mid range where the grain has faded. Modelled as squares of
  // side 2 fitting_half_size_m aligned with the pixel's footprint (see fitting_coverage).
  double fitting_pitch_m = 1.5;       // grid spacing along the deck's x and y; 0 = no fittings
  double fitting_half_size_m = 0.08;
  double fitting_darkening = 0.6;     // albedo x (1 - this) inside a fitting
};

// A pixel's patch on a surface: long along the view direction at grazing incidence, short across
// it. The noise layers, which have no direction, are filtered by the longest extent (never
// aliasing); small marks like the deck fittings are filtered along each axis, so they stay sharp
// across the view instead of smearing with the foreshortening.
struct SurfaceFootprint {
  double major_m = 0.0;  // extent along major_direction_uv
  double minor_m = 0.0;  // extent across it
  // The long axis's direction in the surface's uv, not normalised (only the few samples near a
  // fitting need it as a unit vector); zero for a round footprint.
  Eigen::Vector2d major_direction_uv = Eigen::Vector2d::Zero();
  static SurfaceFootprint round(double diameter_m) {
    return {diameter_m, diameter_m, Eigen::Vector2d::Zero()};
  }
};

struct MaterialTextureConfig {
  int octaves = 7;            // coarsest / 2^6: a 0.5 m scale reaches ~8 mm (the deck's specks
                              // are a separate layer, see DeckWearConfig)
  double persistence = 0.95;  // amplitude ratio of successive octaves: fine grain stays visible
  std::uint64_t seed = 0x7E47u;  // per-material streams derive from it: textures are static
  DeckWearConfig wear;
};

// Which parts of a material's albedo vary slowly enough over a small patch (a renderer's block of
// pixels) to be evaluated at the patch's corners and interpolated: the leading octaves of the
// base texture and whole wear layers whose finest cell is at least a given size.
struct AlbedoSplit {
  int base_octaves = 0;  // leading base-texture octaves taken from CoarseAlbedo
  bool stain = false, tyre = false, grain = false;  // wear layers taken from CoarseAlbedo
  bool any() const { return base_octaves > 0 || stain || tyre || grain; }
};

// The coarse parts of an AlbedoSplit at one point: the base octaves' noise sum and the stain,
// tyre and grain factors. All are smooth at the patch's scale, so interpolating them between
// corners is accurate; CoarseAlbedo::bilinear does that.
struct CoarseAlbedo {
  std::array<float, 4> values{0.f, 1.f, 1.f, 1.f};  // base noise, stain, tyre, grain factors
  static CoarseAlbedo bilinear(const CoarseAlbedo& c00, const CoarseAlbedo& c10,
                               const CoarseAlbedo& c01, const CoarseAlbedo& c11, float tx, float ty);
};

class MaterialTextures {
 public:
  explicit MaterialTextures(const MaterialTextureConfig& config = {}) : config_(config) {}

  // Rebuilds the textures when the material table differs from the one they were built for.
  void update(const std::vector<SurfaceMaterial>& materials);

  std::size_t size() const { return materials_.size(); }
  const SurfaceMaterial& material(std::uint16_t index) const { return materials_[index]; }
  // Albedo in [0, 1] of `material` around uv (metres), averaged over a footprint_m patch.
  double albedo(std::uint16_t material, const Eigen::Vector2d& uv, double footprint_m) const;
  // Fraction of the footprint around uv that falls on a deck fitting, in [0, 1].
  double fitting_coverage(const Eigen::Vector2d& uv, const SurfaceFootprint& footprint) const;

  // The split whose coarse parts all have cells of at least min_cell_m.
  AlbedoSplit split(std::uint16_t material, double min_cell_m) const;
  CoarseAlbedo coarse(std::uint16_t material, const Eigen::Vector2d& uv, const AlbedoSplit& split) const;
  // albedo() over an oriented footprint, with the split's coarse parts taken from `coarse`
  // instead of evaluated at uv.
  double albedo(std::uint16_t material, const Eigen::Vector2d& uv, const SurfaceFootprint& footprint,
                const AlbedoSplit& split, const CoarseAlbedo& coarse) const;

  // The albedo() above for four samples at once (a renderer's row of a planar pixel block, all of
  // one material and split): each lane is what albedo() returns for it, with the noise layers
  // evaluated for the four lanes together (ProceduralTexture::albedo_lanes).
  static constexpr int kLanes = ProceduralTexture::kLanes;
  template <typename T>
  using Lanes = std::array<T, kLanes>;
  // A SurfaceFootprint per lane, one register pair per field.
  struct FootprintLanes {
    simd::Double4 major_m, minor_m, major_u, major_v;  // major_u, major_v: major_direction_uv
  };
  simd::Double4 albedo_lanes(std::uint16_t material, const simd::Double4& u, const simd::Double4& v,
                             const FootprintLanes& footprint, const AlbedoSplit& split,
                             const Lanes<CoarseAlbedo>& coarse) const;

 private:
  MaterialTextureConfig config_;
  std::vector<SurfaceMaterial> materials_;
  std::vector<ProceduralTexture> textures_;
  std::vector<ProceduralTexture> stains_, tyres_, grains_;  // per material; used for kind deck only
  double stain_factor(std::size_t material, const Eigen::Vector2d& uv, double footprint_m) const;
  double tyre_factor(std::size_t material, const Eigen::Vector2d& uv, double footprint_m) const;
  double grain_factor(std::size_t material, const Eigen::Vector2d& uv, double footprint_m) const;
};

}  // namespace deckloc::sim
