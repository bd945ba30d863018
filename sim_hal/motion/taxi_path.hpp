#pragma once
// The aircraft's taxi on the deck: a filleted waypoint route driven with an acceleration-limited
// speed profile, from rest to rest, heading along the path tangent. T_D_B(t) is the taxi alone
// (no airframe shake): the body origin stays at a constant height above the deck plane.
#include <vector>

#include "sim_hal/motion/kinematics.hpp"
#include "sim_hal/motion/speed_profile.hpp"
#include "sim_hal/motion/taxi_route_geometry.hpp"

namespace deckloc::sim::motion {

// A 40 m run up the deck, a left turn onto a 20 m crossing, a right turn back to the bow.
std::vector<TaxiWaypoint> default_taxi_waypoints();

struct TaxiPathConfig {
  std::vector<TaxiWaypoint> waypoints = default_taxi_waypoints();  // >= 2
  double min_turn_radius_m = 6.0;    // > 0; every corner is filleted with exactly this radius
  double max_acceleration_mps2 = 0.5;  // > 0; both speeding up and braking
  // Height of the body origin above the deck plane. 0 puts B on the deck (the origin is taken at
  // the gear's ground-contact level); set the real value when sensors are mounted relative to a
  // body origin higher up the airframe.
  double body_height_m = 0.0;
};

class TaxiPath {
 public:
  // Throws std::invalid_argument as TaxiRouteGeometry does, and for a bad acceleration or height.
  explicit TaxiPath(const TaxiPathConfig& config);

  // T_D_B with velocity and acceleration in D and yaw rate / yaw acceleration in B. Before t = 0
  // the aircraft waits at the first waypoint, after duration_s() at the last.
  Kinematics body_in_deck(double t_s) const;
  Eigen::Isometry3d T_D_B(double t_s) const { return body_in_deck(t_s).T_a_b; }

  double duration_s() const { return profile_.duration_s(); }
  double length_m() const { return geometry_.length_m(); }
  // Times at which acceleration or yaw rate may step (speed-phase changes, line/arc junctions),
  // sorted: analytic derivatives are one-sided there, so finite differences must avoid them.
  std::vector<double> discontinuity_times() const;

  const TaxiRouteGeometry& geometry() const { return geometry_; }
  const SpeedProfile& speed_profile() const { return profile_; }

 private:
  TaxiPathConfig config_;
  TaxiRouteGeometry geometry_;
  SpeedProfile profile_;
};

}  // namespace deckloc::sim::motion
