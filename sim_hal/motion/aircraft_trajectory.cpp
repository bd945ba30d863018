#include "sim_hal/motion/aircraft_trajectory.hpp"

namespace deckloc::sim::motion {

AircraftTrajectory::AircraftTrajectory(const AircraftTrajectoryConfig& config)
    : ship_(config.ship), taxi_(config.taxi), shake_(config.shake) {}

Kinematics AircraftTrajectory::body_in_deck(double t_s) const {
  return apply_shake(taxi_.body_in_deck(t_s), shake_.body_in_taxi_frame(t_s));
}

Kinematics AircraftTrajectory::body_in_world(double t_s) const {
  return compose(ship_.deck_in_world(t_s), body_in_deck(t_s));
}

}  // namespace deckloc::sim::motion
