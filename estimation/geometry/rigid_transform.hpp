#pragma once
// Small conversions every estimator and the evaluation share. Rotations are Eigen types inside
// estimation/; roll/pitch/yaw follow R = Rz(yaw) * Ry(pitch) * Rx(roll) (REP-103, radians).
#include <Eigen/Geometry>

namespace deckloc::est {

using Isometry3 = Eigen::Isometry3d;

Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw);
// Inverse of rotation_from_rpy; pitch in [-pi/2, pi/2].
Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R);

Isometry3 make_isometry(const Eigen::Vector3d& t, const Eigen::Quaterniond& q);

// Angle of the rotation part of T, radians in [0, pi].
double rotation_angle(const Isometry3& T);

// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

// [v]x: the matrix of v x . (cross product on the left).
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

}  // namespace deckloc::est
