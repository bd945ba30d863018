#pragma once
// The aircraft body in the inertial world: ship motion, taxi and airframe shake composed,
//   T_W_B(t) = T_W_D(t) * T_D_taxi(t) * T_taxi_B(t),
// with the derivatives chained by compose() (kinematics.cpp derives the rule). This is the
// ground truth every simulated sensor samples.
#include "sim_hal/motion/airframe_shake.hpp"
#include "sim_hal/motion/kinematics.hpp"
#include "sim_hal/motion/ship_motion.hpp"
#include "sim_hal/motion/taxi_path.hpp"

namespace deckloc::sim::motion {

struct AircraftTrajectoryConfig {
  ShipMotionConfig ship;
  TaxiPathConfig taxi;
  AirframeShakeConfig shake;
};

class AircraftTrajectory {
 public:
  // Throws std::invalid_argument from any of the three models.
  explicit AircraftTrajectory(const AircraftTrajectoryConfig& config);

  // T_W_B; acceleration_a is the body's linear acceleration in W, angular_velocity_b its rate in B.
  Kinematics body_in_world(double t_s) const;
  // T_D_B = taxi * shake, the pose the localization estimates.
  Kinematics body_in_deck(double t_s) const;
  Kinematics deck_in_world(double t_s) const { return ship_.deck_in_world(t_s); }

  Eigen::Isometry3d T_W_B(double t_s) const { return body_in_world(t_s).T_a_b; }
  Eigen::Isometry3d T_D_B(double t_s) const { return body_in_deck(t_s).T_a_b; }

  const ShipMotion& ship() const { return ship_; }
  const TaxiPath& taxi() const { return taxi_; }
  const AirframeShake& shake() const { return shake_; }

 private:
  ShipMotion ship_;
  TaxiPath taxi_;
  AirframeShake shake_;
};

}  // namespace deckloc::sim::motion
