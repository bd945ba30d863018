#include "sim_hal/sensors/material_textures.hpp"

#include <algorithm>

#include "sim_hal/synthetic/synthetic_random.hpp"

namespace deckloc::sim {

namespace {

bool same_optics(const SurfaceMaterial& a, const SurfaceMaterial& b) {
  return a.kind == b.kind && a.albedo == b.albedo && a.texture_contrast == b.texture_contrast &&
         a.texture_scale_m == b.texture_scale_m && a.specular == b.specular &&
         a.reflectivity == b.reflectivity && a.name == b.name;
}

TextureOptions texture_options(const SurfaceMaterial& m, const MaterialTextureConfig& config) {
  TextureOptions options;
  options.mean_albedo = m.albedo;
  options.noise_amplitude = std::clamp(m.texture_contrast, 0.f, 1.f) * m.albedo;
  options.coarsest_cell_m = m.texture_scale_m;
  options.octaves = config.octaves;
  options.persistence = config.persistence;
  options.stripe_period_u_m = 0.0;  // paint lines are geometry in the world, not texture
  options.stripe_period_v_m = 0.0;
  return options;
}

}  // namespace

void MaterialTextures::update(const std::vector<SurfaceMaterial>& materials) {
  const bool unchanged =
      materials.size() == materials_.size() &&
      std::equal(materials.begin(), materials.end(), materials_.begin(), same_optics);
  if (unchanged) return;
  materials_ = materials;
  textures_.clear();
  textures_.reserve(materials.size());
  for (std::size_t i = 0; i < materials.size(); ++i) {
    textures_.emplace_back(texture_options(materials[i], config_), derive_seed(config_.seed, i));
  }
}

double MaterialTextures::albedo(std::uint16_t material, const Eigen::Vector2d& uv,
                                double footprint_m) const {
  const SurfaceMaterial& m = materials_[material];
  if (m.texture_contrast <= 0.f) return m.albedo;
  return textures_[material].albedo(uv.x(), uv.y(), TextureFootprint::round(footprint_m));
}

}  // namespace deckloc::sim
