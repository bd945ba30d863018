#pragma once
// The solid geometry as one triangle soup for Embree, with what each triangle is (material,
// owner, plane, texture axes) kept beside it in double precision: Embree finds which triangle a
// ray hits in float, the caster then recomputes range and point exactly from that plane.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sim_hal/world/convex_polygon.hpp"
#include "sim_hal/world/oriented_box.hpp"

namespace deckloc::sim::world {

struct TriangleSurface {
  std::uint16_t material = 0;
  std::uint32_t object = 0;         // index into DeckWorld::objects(), or kNoObject for the deck
  bool deck_top = false;            // the paint layer decides this face's material
  Eigen::Vector3d normal_D = Eigen::Vector3d::UnitZ();  // unit, pointing out of the solid
  double plane_offset_m = 0.0;      // normal . p for every point p of the triangle
  Eigen::Vector3d u_axis_D = Eigen::Vector3d::UnitX();  // in-plane axes: surface_uv = (p.u, p.v)
  Eigen::Vector3d v_axis_D = Eigen::Vector3d::UnitY();
};

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices_D;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // indices into vertices_D
  std::vector<TriangleSurface> surfaces;                // one per triangle

  // Six faces, two triangles each, texture axes along the box's own axes.
  void add_box(const OrientedBox& box, std::uint16_t material, std::uint32_t object);

  // A convex deck slab: top face (flagged deck_top, textured in deck x, y), bottom face and one
  // wall per outline edge (textured along the edge and up).
  void add_deck_slab(const Polygon2& outline_ccw, double top_z_m, double bottom_z_m,
                     std::uint16_t top_material, std::uint16_t edge_material, std::uint32_t object);

 private:
  // A planar convex polygon (corners in order) as a triangle fan sharing `surface`.
  void add_convex_face(const std::vector<Eigen::Vector3d>& corners, TriangleSurface surface);
};

}  // namespace deckloc::sim::world
