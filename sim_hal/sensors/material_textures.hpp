#pragma once
// One band-limited procedural texture per world material (sim_hal/synthetic/procedural_texture),
// so the renderer shows the non-skid grain, paint wear and water pattern without aliasing.
//
// A material's texture has mean `albedo` and swings by texture_contrast * albedo around it (the
// contrast is relative, Michelson-style, so a dark deck never clips to black), with its coarsest
// wavelength texture_scale_m and `octaves` finer ones. Sampled with the footprint of a pixel on
// the surface, finer octaves fade to their mean instead of aliasing into false corners.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim_hal/synthetic/procedural_texture.hpp"
#include "sim_hal/world/deck_world.hpp"

namespace deckloc::sim {

struct MaterialTextureConfig {
  int octaves = 8;            // coarsest / 2^7: a 1 m scale reaches ~8 mm (non-skid grain)
  double persistence = 0.85;  // amplitude ratio of successive octaves: fine grain stays visible
  std::uint64_t seed = 0x7E47u;  // per-material streams derive from it: textures are static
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

 private:
  MaterialTextureConfig config_;
  std::vector<SurfaceMaterial> materials_;
  std::vector<ProceduralTexture> textures_;
};

}  // namespace deckloc::sim
