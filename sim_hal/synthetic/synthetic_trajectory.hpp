#pragma once
// The vehicle's path in the synthetic world: constant speed along a circular arc on the ground
// plane, starting at the world origin heading +x and turning left. The body frame (x forward,
// y left, z up) sits on the ground, so world = deck frame D = body at t = 0.
#include <Eigen/Geometry>

namespace deckloc::sim {

struct TrajectoryOptions {
  double speed_mps = 1.5;       // > 0; taxiing speed
  double turn_radius_m = 30.0;  // > 0; 10 s at 1.5 m/s turns by 0.5 rad (29 degrees)
};

class SyntheticTrajectory {
 public:
  explicit SyntheticTrajectory(const TrajectoryOptions& options);

  Eigen::Isometry3d T_world_body(double t_s) const;
  // The pose after travelling `arc_length_m` along the path (t = arc length / speed).
  Eigen::Isometry3d T_world_body_at_distance(double arc_length_m) const;
  double speed_mps() const { return options_.speed_mps; }

 private:
  TrajectoryOptions options_;
};

}  // namespace deckloc::sim
