#include "sim_hal/world/material_table.hpp"

#include <array>
#include <limits>
#include <utility>

namespace deckloc::sim::world {
namespace {

const std::array<std::pair<const char*, SurfaceKind>, 7> kKindNames = {{
    {"deck", SurfaceKind::kDeck},
    {"paint", SurfaceKind::kPaint},
    {"structure", SurfaceKind::kStructure},
    {"object", SurfaceKind::kObject},
    {"crew", SurfaceKind::kCrew},
    {"aircraft", SurfaceKind::kAircraft},
    {"sea", SurfaceKind::kSea},
}};

// RayHit::material is 16 bits wide.
constexpr std::size_t kMaxMaterials = std::numeric_limits<std::uint16_t>::max();

SurfaceMaterial read_material(const std::string& name, const SceneField& field) {
  field.allow_only({"kind", "albedo", "reflectivity", "texture_contrast", "texture_scale_m", "specular"});
  SurfaceMaterial material;
  material.name = name;
  material.kind = read_surface_kind(field.child("kind"));
  material.albedo = static_cast<float>(field.child("albedo").number_in(0.0, 1.0));
  material.reflectivity = static_cast<float>(field.child("reflectivity").number_in(0.0, 1.0));
  if (field.has("texture_contrast")) {
    material.texture_contrast = static_cast<float>(field.child("texture_contrast").number_in(0.0, 1.0));
  }
  if (field.has("texture_scale_m")) {
    material.texture_scale_m = static_cast<float>(field.child("texture_scale_m").positive());
  }
  if (field.has("specular")) {
    material.specular = static_cast<float>(field.child("specular").number_in(0.0, 1.0));
  }
  return material;
}

}  // namespace

SurfaceKind read_surface_kind(const SceneField& kind_field) {
  const std::string text = kind_field.text();
  for (const auto& [name, kind] : kKindNames) {
    if (text == name) return kind;
  }
  kind_field.fail("unknown kind (deck, paint, structure, object, crew, aircraft, sea)");
}

MaterialTable MaterialTable::read(const SceneField& materials) {
  MaterialTable table;
  for (const auto& [name, field] : materials.entries()) {
    if (table.materials_.size() == kMaxMaterials) field.fail("too many materials");
    if (table.find(name)) field.fail("duplicate material name");
    table.materials_.push_back(read_material(name, field));
  }
  if (table.materials_.empty()) materials.fail("no materials declared");
  return table;
}

std::optional<std::uint16_t> MaterialTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < materials_.size(); ++i) {
    if (materials_[i].name == name) return static_cast<std::uint16_t>(i);
  }
  return std::nullopt;
}

std::uint16_t MaterialTable::resolve(const SceneField& name_field) const {
  const std::optional<std::uint16_t> index = find(name_field.text());
  if (!index) name_field.fail("unknown material");
  return *index;
}

}  // namespace deckloc::sim::world
