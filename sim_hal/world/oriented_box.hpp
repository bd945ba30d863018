#pragma once
// A box with any orientation in the deck frame: the one convex solid the scene is built from
// (island blocks, crates, aircraft parts) and the shape of the hull in collision checks.
#include <Eigen/Geometry>

namespace deckloc::sim::world {

struct OrientedBox {
  Eigen::Vector3d center_D = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes_D = Eigen::Matrix3d::Identity();  // columns: the box's unit axes in D
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();

  // Corner i (0..7): bit k of i picks the + or - side along axis k.
  Eigen::Vector3d corner(int i) const {
    Eigen::Vector3d p = center_D;
    for (int k = 0; k < 3; ++k) {
      const double side = ((i >> k) & 1) != 0 ? 1.0 : -1.0;
      p += side * half_extents_m[k] * axes_D.col(k);
    }
    return p;
  }

  Eigen::AlignedBox3d bounds() const {
    Eigen::AlignedBox3d box;
    for (int i = 0; i < 8; ++i) box.extend(corner(i));
    return box;
  }
};

}  // namespace deckloc::sim::world
