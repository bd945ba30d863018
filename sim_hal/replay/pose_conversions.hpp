#pragma once
// Conversions between the HAL's plain Pose3, Eigen isometries and the KITTI text form of a pose
// (a 3x4 matrix [R | t] written row-major as 12 numbers). The HAL avoids Eigen, so sim_hal converts
// at its edges; these helpers are the one place that does it.
#include <Eigen/Geometry>
#include <array>

#include "hal/geometry_types.hpp"

namespace deckloc::sim {

// 3x4 row-major [R | t], the layout of KITTI's poses/NN.txt lines and calib.txt's Tr.
using KittiMatrix3x4 = std::array<double, 12>;

Eigen::Isometry3d isometry_from_pose(const hal::Pose3& pose);
// The quaternion is normalised and its sign chosen with w >= 0, so equal rotations compare equal.
hal::Pose3 pose_from_isometry(const Eigen::Isometry3d& T);

// KITTI matrices are printed with 6-7 significant digits, so their rotation part is orthonormal
// only to ~1e-6; it is projected onto the nearest rotation (SVD) so that inverses stay exact.
Eigen::Isometry3d isometry_from_kitti(const KittiMatrix3x4& m);
KittiMatrix3x4 kitti_from_isometry(const Eigen::Isometry3d& T);

}  // namespace deckloc::sim
