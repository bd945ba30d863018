#include "sim_hal/motion/taxi_route_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace deckloc::sim::motion {

namespace {

// Pieces shorter than this (a line fully eaten by its fillets, a corner with no turn) are dropped.
constexpr double kNegligibleLength_m = 1e-9;

[[noreturn]] void reject(const std::string& what) {
  throw std::invalid_argument("taxi path: " + what);
}

void validate_waypoints(const std::vector<TaxiWaypoint>& waypoints, double turn_radius_m) {
  if (waypoints.size() < 2) {
    std::ostringstream message;
    message << "need at least 2 waypoints, got " << waypoints.size();
    reject(message.str());
  }
  if (!(turn_radius_m > 0.0) || !std::isfinite(turn_radius_m)) {
    std::ostringstream message;
    message << "minimum turn radius must be > 0 and finite, got " << turn_radius_m << " m";
    reject(message.str());
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const TaxiWaypoint& w = waypoints[i];
    if (!w.position_D.allFinite()) {
      std::ostringstream message;
      message << "waypoint " << i << " has a non-finite position (" << w.position_D.x() << ", "
              << w.position_D.y() << ")";
      reject(message.str());
    }
    const bool has_segment = i + 1 < waypoints.size();
    if (has_segment && (!(w.speed_to_next_mps > 0.0) || !std::isfinite(w.speed_to_next_mps))) {
      std::ostringstream message;
      message << "waypoint " << i << " speed must be > 0 and finite, got " << w.speed_to_next_mps
              << " m/s";
      reject(message.str());
    }
    if (has_segment && (waypoints[i + 1].position_D - w.position_D).norm() <= kNegligibleLength_m) {
      std::ostringstream message;
      message << "waypoint " << i + 1 << " coincides with waypoint " << i << " at ("
              << w.position_D.x() << ", " << w.position_D.y() << ")";
      reject(message.str());
    }
  }
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

// Fillet at corner i with turn angle D (signed, + left) and radius r: the arc is tangent to both
// segments at distance r tan(|D|/2) from the corner and has length r |D|, so it shortens the route
// by 2 r tan(|D|/2) - r |D|.
TaxiRouteGeometry::TaxiRouteGeometry(const std::vector<TaxiWaypoint>& waypoints, double turn_radius_m) {
  validate_waypoints(waypoints, turn_radius_m);
  const std::size_t segments = waypoints.size() - 1;

  std::vector<Eigen::Vector2d> direction(segments);
  std::vector<double> segment_length(segments);
  for (std::size_t i = 0; i < segments; ++i) {
    const Eigen::Vector2d delta = waypoints[i + 1].position_D - waypoints[i].position_D;
    segment_length[i] = delta.norm();
    direction[i] = delta / segment_length[i];
  }
  // turn[i], tangent[i]: at waypoint i; zero at the two ends, where the aircraft is at rest.
  std::vector<double> turn(waypoints.size(), 0.0), tangent(waypoints.size(), 0.0);
  for (std::size_t i = 1; i < segments; ++i) {
    turn[i] = std::atan2(cross2(direction[i - 1], direction[i]), direction[i - 1].dot(direction[i]));
    tangent[i] = turn_radius_m * std::tan(0.5 * std::abs(turn[i]));
  }
  for (std::size_t i = 0; i < segments; ++i) {
    const double needed = tangent[i] + tangent[i + 1];
    if (needed > segment_length[i] + kNegligibleLength_m) {
      std::ostringstream message;
      message << "turn radius " << turn_radius_m << " m does not fit between waypoint " << i
              << " and waypoint " << i + 1 << ": the fillets need " << needed
              << " m but the segment is " << segment_length[i] << " m long";
      reject(message.str());
    }
  }

  double heading = std::atan2(direction[0].y(), direction[0].x());
  double distance = 0.0;
  auto add_piece = [&](const Eigen::Vector2d& start, double length, double curvature, double speed) {
    if (length <= kNegligibleLength_m) return;
    pieces_.push_back({distance, length, start, heading, curvature, speed});
    distance += length;
  };
  for (std::size_t i = 0; i < segments; ++i) {
    const double speed = waypoints[i].speed_to_next_mps;
    const Eigen::Vector2d line_start = waypoints[i].position_D + tangent[i] * direction[i];
    add_piece(line_start, segment_length[i] - tangent[i] - tangent[i + 1], 0.0, speed);
    const std::size_t corner = i + 1;
    if (corner < segments && turn[corner] != 0.0) {
      const Eigen::Vector2d arc_start = waypoints[corner].position_D - tangent[corner] * direction[i];
      const double curvature = std::copysign(1.0 / turn_radius_m, turn[corner]);
      const double arc_speed = std::min(speed, waypoints[corner].speed_to_next_mps);
      add_piece(arc_start, turn_radius_m * std::abs(turn[corner]), curvature, arc_speed);
      heading += turn[corner];
    }
  }
  length_m_ = distance;
}

const RoutePiece& TaxiRouteGeometry::piece_at(double distance_m) const {
  // First piece whose end lies beyond the distance; the last piece for anything past the end.
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), distance_m,
                             [](double d, const RoutePiece& p) { return d < p.start_distance_m + p.length_m; });
  return it == pieces_.end() ? pieces_.back() : *it;
}

RoutePoint TaxiRouteGeometry::point_at(double distance_m) const {
  const RoutePiece& piece = piece_at(distance_m);
  const double s = std::clamp(distance_m - piece.start_distance_m, 0.0, piece.length_m);
  const double k = piece.curvature_per_m;
  const double h0 = piece.start_heading_rad;
  RoutePoint point;
  point.heading_rad = h0 + k * s;
  point.curvature_per_m = k;
  if (k == 0.0) {
    point.position_D = piece.start_D + s * Eigen::Vector2d(std::cos(h0), std::sin(h0));
  } else {
    // Integral of the unit tangent (cos h, sin h) with h = h0 + k s.
    point.position_D = piece.start_D + Eigen::Vector2d(std::sin(point.heading_rad) - std::sin(h0),
                                                       std::cos(h0) - std::cos(point.heading_rad)) / k;
  }
  return point;
}

}  // namespace deckloc::sim::motion
