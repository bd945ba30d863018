#include "sim_hal/motion/taxi_path.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace deckloc::sim::motion {

namespace {

std::vector<SpeedLimitInterval> speed_limits(const TaxiRouteGeometry& geometry) {
  std::vector<SpeedLimitInterval> intervals;
  for (const RoutePiece& piece : geometry.pieces()) {
    intervals.push_back({piece.length_m, piece.speed_limit_mps});
  }
  return intervals;
}

const TaxiPathConfig& validated(const TaxiPathConfig& config) {
  if (!std::isfinite(config.body_height_m)) {
    std::ostringstream message;
    message << "taxi path: body height must be finite, got " << config.body_height_m << " m";
    throw std::invalid_argument(message.str());
  }
  return config;
}

}  // namespace

std::vector<TaxiWaypoint> default_taxi_waypoints() {
  return {{{0.0, 0.0}, 2.0}, {{40.0, 0.0}, 1.5}, {{40.0, 20.0}, 2.5}, {{80.0, 20.0}, 0.0}};
}

TaxiPath::TaxiPath(const TaxiPathConfig& config)
    : config_(validated(config)),
      geometry_(config.waypoints, config.min_turn_radius_m),
      profile_(speed_limits(geometry_), config.max_acceleration_mps2) {}

// With distance s(t), heading h(s) = h0 + k s on the current piece and unit tangent
// t(h) = (cos h, sin h), normal n(h) = (-sin h, cos h):
//   velocity     = s' t
//   acceleration = s'' t + s' dt/dt = s'' t + s'^2 k n      (tangential + centripetal)
//   yaw rate     = dh/dt = k s',   yaw acceleration = k s''  (k constant on a piece)
// The body only yaws, so its angular velocity in B is (0, 0, yaw rate).
Kinematics TaxiPath::body_in_deck(double t_s) const {
  const AlongTrackMotion along = profile_.at(t_s);
  const RoutePoint point = geometry_.point_at(along.distance_m);
  const double h = point.heading_rad, k = point.curvature_per_m;
  const Eigen::Vector3d tangent(std::cos(h), std::sin(h), 0.0);
  const Eigen::Vector3d normal(-std::sin(h), std::cos(h), 0.0);

  Kinematics body;
  body.T_a_b.linear() = Eigen::AngleAxisd(h, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  body.T_a_b.translation() = Eigen::Vector3d(point.position_D.x(), point.position_D.y(), config_.body_height_m);
  body.velocity_a = along.speed_mps * tangent;
  body.acceleration_a = along.acceleration_mps2 * tangent + along.speed_mps * along.speed_mps * k * normal;
  body.angular_velocity_b = Eigen::Vector3d(0.0, 0.0, k * along.speed_mps);
  body.angular_acceleration_b = Eigen::Vector3d(0.0, 0.0, k * along.acceleration_mps2);
  return body;
}

std::vector<double> TaxiPath::discontinuity_times() const {
  std::vector<double> times;
  for (const SpeedPhase& phase : profile_.phases()) times.push_back(phase.start_time_s);
  for (const RoutePiece& piece : geometry_.pieces()) {
    times.push_back(profile_.time_at_distance(piece.start_distance_m));
  }
  times.push_back(profile_.duration_s());
  std::sort(times.begin(), times.end());
  return times;
}

}  // namespace deckloc::sim::motion
