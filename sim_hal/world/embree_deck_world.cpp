#include "sim_hal/world/embree_deck_world.hpp"

#include <cmath>

#include "sim_hal/world/hull_collision.hpp"
#include "sim_hal/world/scene_file_reader.hpp"
#include "sim_hal/world/sea_hit.hpp"

namespace deckloc::sim {

std::unique_ptr<DeckWorld> DeckWorld::load(const std::string& scene_file) {
  return std::make_unique<world::EmbreeDeckWorld>(world::read_scene_file(scene_file));
}

namespace world {
namespace {

// Paint grid cell edge: a few times the typical stroke width, so a cell holds only a few
// candidate patches while the grid over a 330 m x 77 m deck stays a few thousand cells.
constexpr double kPaintCellSizeM = 2.0;
// |n . direction| below this is a ray running along a face; keep Embree's range for it.
constexpr double kGrazingCosine = 1e-9;

TriangleMesh build_mesh(const SceneDescription& scene) {
  TriangleMesh mesh;
  for (const DeckSlab& slab : scene.deck.slabs) {
    mesh.add_deck_slab(slab.outline_ccw, scene.deck.top_z_m, scene.deck.bottom_z_m,
                       scene.deck.surface_material, scene.deck.edge_material, kNoObject);
  }
  for (std::size_t i = 0; i < scene.solids.size(); ++i) {
    for (const SolidPart& part : scene.solids[i].parts) {
      mesh.add_box(part.box, part.material, static_cast<std::uint32_t>(i));
    }
  }
  return mesh;
}

WorldObject world_object(const SolidDescription& solid) {
  Eigen::AlignedBox3d bounds;
  for (const SolidPart& part : solid.parts) bounds.extend(part.box.bounds());
  return {solid.name, solid.kind, bounds.min(), bounds.max()};
}

Eigen::AlignedBox2d deck_bounds(const DeckDescription& deck) {
  Eigen::AlignedBox2d box;
  for (const DeckSlab& slab : deck.slabs) box.extend(bounds_of(slab.outline_ccw));
  return box;
}

bool bounds_overlap(const OrientedBox& box, const WorldObject& object) {
  return box.bounds().intersects(Eigen::AlignedBox3d(object.min_D, object.max_D));
}

}  // namespace

EmbreeDeckWorld::EmbreeDeckWorld(SceneDescription scene)
    : materials_(std::move(scene.materials)),
      sea_material_(scene.sea_material),
      deck_outline_(deck_bounds(scene.deck)),
      paint_(std::move(scene.paint), kPaintCellSizeM),
      mesh_(build_mesh(scene)),
      embree_(mesh_) {
  for (const SolidDescription& solid : scene.solids) {
    objects_.push_back(world_object(solid));
    std::vector<OrientedBox>& parts = object_parts_.emplace_back();
    for (const SolidPart& part : solid.parts) parts.push_back(part.box);
  }
}

std::optional<RayHit> EmbreeDeckWorld::cast_solids(const Eigen::Vector3d& origin_D,
                                                   const Eigen::Vector3d& direction_D,
                                                   double max_range_m) const {
  const std::optional<EmbreeTriangleScene::Hit> found = embree_.intersect(origin_D, direction_D, max_range_m);
  if (!found) return std::nullopt;
  const TriangleSurface& surface = mesh_.surfaces[found->triangle];

  RayHit hit;
  const double cosine = surface.normal_D.dot(direction_D);
  // Embree works in float (~1e-5 m at 100 m); the plane in double gives the exact range.
  hit.range_m = std::abs(cosine) < kGrazingCosine
                    ? static_cast<double>(found->range_m)
                    : (surface.plane_offset_m - surface.normal_D.dot(origin_D)) / cosine;
  hit.point_D = origin_D + hit.range_m * direction_D;
  hit.normal_D = cosine <= 0.0 ? surface.normal_D : Eigen::Vector3d(-surface.normal_D);
  hit.object = surface.object;
  hit.surface_uv_m = {hit.point_D.dot(surface.u_axis_D), hit.point_D.dot(surface.v_axis_D)};
  hit.material = surface.material;
  if (surface.deck_top) {
    if (const std::optional<std::uint16_t> paint = paint_.material_at(hit.point_D.head<2>())) hit.material = *paint;
  }
  return hit;
}

bool EmbreeDeckWorld::cast(const Eigen::Vector3d& origin_D, const Eigen::Vector3d& direction_D,
                           double max_range_m, const SeaSurface& sea, RayHit& hit) const {
  const std::optional<RayHit> solid = cast_solids(origin_D, direction_D, max_range_m);
  // The sea counts only in front of the nearest solid: under the deck it is hidden.
  const double sea_limit_m = solid ? solid->range_m : max_range_m;
  if (const std::optional<RayHit> water = intersect_sea(sea, origin_D, direction_D, sea_limit_m, sea_material_)) {
    hit = *water;
    return true;
  }
  if (solid) {
    hit = *solid;
    return true;
  }
  return false;
}

std::string EmbreeDeckWorld::first_collision(const std::vector<Eigen::Isometry3d>& hull_poses_D,
                                             const HullBox& hull) const {
  for (const Eigen::Isometry3d& T_D_B : hull_poses_D) {
    const OrientedBox hull_D = hull_box_in_deck(T_D_B, hull);
    for (std::size_t i = 0; i < objects_.size(); ++i) {
      if (!bounds_overlap(hull_D, objects_[i])) continue;  // cheap reject before GJK
      for (const OrientedBox& part : object_parts_[i]) {
        if (boxes_intersect(hull_D, part)) return objects_[i].name;
      }
    }
  }
  return {};
}

}  // namespace world
}  // namespace deckloc::sim
