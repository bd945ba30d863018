#pragma once
// Roll-pitch-yaw angles (ZYX: R = Rz(yaw) Ry(pitch) Rx(roll)) with their rates and accelerations,
// turned into a rotation with body-frame angular velocity and acceleration. Ship, airframe shake
// and mount vibration all describe attitude by angle histories; this is the one place that maps
// angle derivatives to the body rates an IMU measures.
#include <Eigen/Geometry>

namespace deckloc::sim::motion {

struct EulerAngleMotion {
  Eigen::Vector3d angles_rad = Eigen::Vector3d::Zero();        // (roll, pitch, yaw)
  Eigen::Vector3d rates_radps = Eigen::Vector3d::Zero();       // time derivatives
  Eigen::Vector3d accelerations_radps2 = Eigen::Vector3d::Zero();
};

struct RotationMotion {
  Eigen::Matrix3d R_a_b = Eigen::Matrix3d::Identity();
  Eigen::Vector3d angular_velocity_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_acceleration_b = Eigen::Vector3d::Zero();
};

Eigen::Matrix3d rotation_from_roll_pitch_yaw(const Eigen::Vector3d& roll_pitch_yaw_rad);

RotationMotion rotation_motion_from_euler(const EulerAngleMotion& euler);

}  // namespace deckloc::sim::motion
