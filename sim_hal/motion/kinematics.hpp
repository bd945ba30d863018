#pragma once
// The pose of a frame b in a frame a together with its first and second time derivatives. Every
// motion model returns one of these, so models compose with a single, once-derived rule
// (compose()) and the IMU reads analytic accelerations and rates instead of differentiating poses.
#include <Eigen/Geometry>

namespace deckloc::sim::motion {

struct Kinematics {
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();
  // Velocity and acceleration of b's origin relative to a, expressed in a.
  Eigen::Vector3d velocity_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_a = Eigen::Vector3d::Zero();
  // Angular velocity of b relative to a, expressed in b: dR_a_b/dt = R_a_b [w]x. Its time
  // derivative is the angular acceleration expressed in b too (the frame-rotation term w x w
  // vanishes), so no separate "in a" version is needed.
  Eigen::Vector3d angular_velocity_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_acceleration_b = Eigen::Vector3d::Zero();
};

// The motion of c in a from the motion of b in a (outer) and of c in b (inner):
// T_a_c = T_a_b * T_b_c with velocities, accelerations and rates chained analytically.
Kinematics compose(const Kinematics& a_b, const Kinematics& b_c);

// A frame that does not move relative to its parent.
Kinematics stationary(const Eigen::Isometry3d& T_a_b);

}  // namespace deckloc::sim::motion
