#pragma once
// The scene's surface materials, declared by name in the file's `materials:` map and referred to
// by name everywhere else; RayHit carries the index into this table.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim_hal/world/deck_world.hpp"
#include "sim_hal/world/scene_field.hpp"

namespace deckloc::sim::world {

class MaterialTable {
 public:
  // Reads `materials:`; each entry needs kind, albedo and reflectivity; texture_contrast,
  // texture_scale_m and specular are optional (defaults from SurfaceMaterial).
  static MaterialTable read(const SceneField& materials);

  const std::vector<SurfaceMaterial>& all() const { return materials_; }
  std::optional<std::uint16_t> find(const std::string& name) const;
  // The index of the material a field names; an unknown name fails naming the field.
  std::uint16_t resolve(const SceneField& name_field) const;

 private:
  std::vector<SurfaceMaterial> materials_;
};

// "deck", "paint", "structure", "object", "crew", "aircraft", "sea"; fails naming the field.
SurfaceKind read_surface_kind(const SceneField& kind_field);

}  // namespace deckloc::sim::world
