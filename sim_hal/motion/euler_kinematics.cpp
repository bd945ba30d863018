#include "sim_hal/motion/euler_kinematics.hpp"

#include <cmath>

namespace deckloc::sim::motion {

Eigen::Matrix3d rotation_from_roll_pitch_yaw(const Eigen::Vector3d& roll_pitch_yaw_rad) {
  return (Eigen::AngleAxisd(roll_pitch_yaw_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(roll_pitch_yaw_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_pitch_yaw_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// With R = Rz(y) Ry(t) Rx(f) (f roll, t pitch, y yaw):
//   R^T dR/dt = [Rx^T Ry^T e_z y' + Rx^T e_y t' + e_x f']x, and
//   Rx^T e_y = (0, cf, -sf), Rx^T Ry^T e_z = (-st, sf ct, cf ct), giving
//   w = (f' - st y',  cf t' + sf ct y',  -sf t' + cf ct y').
// Differentiating each component term by term gives the angular acceleration below.
RotationMotion rotation_motion_from_euler(const EulerAngleMotion& euler) {
  const double f = euler.angles_rad.x(), t = euler.angles_rad.y();
  const double df = euler.rates_radps.x(), dt = euler.rates_radps.y(), dy = euler.rates_radps.z();
  const double ddf = euler.accelerations_radps2.x(), ddt = euler.accelerations_radps2.y(),
               ddy = euler.accelerations_radps2.z();
  const double sf = std::sin(f), cf = std::cos(f), st = std::sin(t), ct = std::cos(t);

  RotationMotion motion;
  motion.R_a_b = rotation_from_roll_pitch_yaw(euler.angles_rad);
  motion.angular_velocity_b = {df - st * dy, cf * dt + sf * ct * dy, -sf * dt + cf * ct * dy};
  motion.angular_acceleration_b = {
      ddf - ct * dt * dy - st * ddy,
      -sf * df * dt + cf * ddt + cf * df * ct * dy - sf * st * dt * dy + sf * ct * ddy,
      -cf * df * dt - sf * ddt - sf * df * ct * dy - cf * st * dt * dy + cf * ct * ddy};
  return motion;
}

}  // namespace deckloc::sim::motion
