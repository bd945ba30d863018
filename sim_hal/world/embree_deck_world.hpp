#pragma once
// DeckWorld backed by Embree: every solid (deck slabs, island, objects) is one triangle mesh
// built once at load; the deck top takes its material from the paint layer and the sea is an
// analytic plane under everything.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim_hal/world/deck_world.hpp"
#include "sim_hal/world/embree_triangle_scene.hpp"
#include "sim_hal/world/oriented_box.hpp"
#include "sim_hal/world/paint_layer.hpp"
#include "sim_hal/world/scene_description.hpp"
#include "sim_hal/world/triangle_mesh.hpp"

namespace deckloc::sim::world {

class EmbreeDeckWorld final : public DeckWorld {
 public:
  explicit EmbreeDeckWorld(SceneDescription scene);

  bool cast(const Eigen::Vector3d& origin_D, const Eigen::Vector3d& direction_D, double max_range_m,
            const SeaSurface& sea, RayHit& hit) const override;
  const std::vector<SurfaceMaterial>& materials() const override { return materials_; }
  const std::vector<WorldObject>& objects() const override { return objects_; }
  Eigen::AlignedBox2d deck_outline() const override { return deck_outline_; }
  std::string first_collision(const std::vector<Eigen::Isometry3d>& hull_poses_D,
                              const HullBox& hull) const override;

 private:
  // The nearest solid surface, with range and point recomputed in double from its plane.
  std::optional<RayHit> cast_solids(const Eigen::Vector3d& origin_D, const Eigen::Vector3d& direction_D,
                                    double max_range_m) const;

  std::vector<SurfaceMaterial> materials_;
  std::uint16_t sea_material_;
  std::vector<WorldObject> objects_;
  std::vector<std::vector<OrientedBox>> object_parts_;  // convex parts per object, for collision
  Eigen::AlignedBox2d deck_outline_;
  PaintLayer paint_;
  TriangleMesh mesh_;
  EmbreeTriangleScene embree_;
};

}  // namespace deckloc::sim::world
