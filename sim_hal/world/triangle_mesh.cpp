#include "sim_hal/world/triangle_mesh.hpp"

namespace deckloc::sim::world {

void TriangleMesh::add_convex_face(const std::vector<Eigen::Vector3d>& corners, TriangleSurface surface) {
  surface.plane_offset_m = surface.normal_D.dot(corners.front());
  const auto first = static_cast<std::uint32_t>(vertices_D.size());
  vertices_D.insert(vertices_D.end(), corners.begin(), corners.end());
  for (std::uint32_t i = 1; i + 1 < corners.size(); ++i) {
    triangles.push_back({first, first + i, first + i + 1});
    surfaces.push_back(surface);
  }
}

void TriangleMesh::add_box(const OrientedBox& box, std::uint16_t material, std::uint32_t object) {
  for (int axis = 0; axis < 3; ++axis) {
    // In-plane axes in ascending order: walls get (horizontal, up), top and bottom (x, y).
    const int u = axis == 0 ? 1 : 0;
    const int v = axis == 2 ? 1 : 2;
    const Eigen::Vector3d e_u = box.axes_D.col(u) * box.half_extents_m[u];
    const Eigen::Vector3d e_v = box.axes_D.col(v) * box.half_extents_m[v];
    for (const double side : {-1.0, 1.0}) {
      const Eigen::Vector3d normal = side * box.axes_D.col(axis);
      const Eigen::Vector3d face_center = box.center_D + normal * box.half_extents_m[axis];
      TriangleSurface surface;
      surface.material = material;
      surface.object = object;
      surface.normal_D = normal;
      surface.u_axis_D = box.axes_D.col(u);
      surface.v_axis_D = box.axes_D.col(v);
      add_convex_face({face_center - e_u - e_v, face_center + e_u - e_v, face_center + e_u + e_v,
                       face_center - e_u + e_v},
                      surface);
    }
  }
}

void TriangleMesh::add_deck_slab(const Polygon2& outline_ccw, double top_z_m, double bottom_z_m,
                                 std::uint16_t top_material, std::uint16_t edge_material,
                                 std::uint32_t object) {
  std::vector<Eigen::Vector3d> top;
  std::vector<Eigen::Vector3d> bottom;
  for (const Eigen::Vector2d& p : outline_ccw) {
    top.emplace_back(p.x(), p.y(), top_z_m);
    bottom.emplace_back(p.x(), p.y(), bottom_z_m);
  }
  TriangleSurface top_surface;
  top_surface.material = top_material;
  top_surface.object = object;
  top_surface.deck_top = true;
  add_convex_face(top, top_surface);

  TriangleSurface bottom_surface = top_surface;
  bottom_surface.material = edge_material;
  bottom_surface.deck_top = false;
  bottom_surface.normal_D = -Eigen::Vector3d::UnitZ();
  add_convex_face(bottom, bottom_surface);

  for (std::size_t i = 0; i < outline_ccw.size(); ++i) {
    const std::size_t j = (i + 1) % outline_ccw.size();
    const Eigen::Vector2d along = (outline_ccw[j] - outline_ccw[i]).normalized();
    TriangleSurface wall = bottom_surface;
    // Counter-clockwise outline: the outside is to the right of each edge.
    wall.normal_D = Eigen::Vector3d(along.y(), -along.x(), 0.0);
    wall.u_axis_D = Eigen::Vector3d(along.x(), along.y(), 0.0);
    wall.v_axis_D = Eigen::Vector3d::UnitZ();
    add_convex_face({bottom[i], bottom[j], top[j], top[i]}, wall);
  }
}

}  // namespace deckloc::sim::world
