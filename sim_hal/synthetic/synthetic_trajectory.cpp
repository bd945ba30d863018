#include "sim_hal/synthetic/synthetic_trajectory.hpp"

#include <cmath>
#include <stdexcept>

namespace deckloc::sim {

SyntheticTrajectory::SyntheticTrajectory(const TrajectoryOptions& options) : options_(options) {
  if (!(options.speed_mps > 0.0) || !(options.turn_radius_m > 0.0)) {
    throw std::invalid_argument("synthetic trajectory: speed and turn radius must be > 0");
  }
}

Eigen::Isometry3d SyntheticTrajectory::T_world_body(double t_s) const {
  return T_world_body_at_distance(options_.speed_mps * t_s);
}

Eigen::Isometry3d SyntheticTrajectory::T_world_body_at_distance(double arc_length_m) const {
  const double radius = options_.turn_radius_m;
  const double yaw = arc_length_m / radius;
  // Circle of the given radius centred at (0, radius): tangent +x at the origin, turning left.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(radius * std::sin(yaw), radius * (1.0 - std::cos(yaw)), 0.0);
  return T;
}

}  // namespace deckloc::sim
