#pragma once
// The taxi route's shape on the deck plane: a polyline through waypoints whose corners are
// rounded by circular-arc fillets of a fixed radius (no clothoids, so curvature, yaw rate and
// lateral acceleration step at each line/arc junction while heading stays continuous). The route
// is a chain of pieces, each a line (curvature 0) or an arc (curvature +-1/radius, + turns left).
#include <vector>

#include <Eigen/Core>

namespace deckloc::sim::motion {

struct TaxiWaypoint {
  Eigen::Vector2d position_D = Eigen::Vector2d::Zero();  // (x to bow, y to port) in metres
  double speed_to_next_mps = 2.0;  // > 0, typical 1-3; the segment to the next waypoint (the last
                                   // waypoint's value is not used)
};

struct RoutePiece {
  double start_distance_m = 0.0;  // arc length from the route start to this piece's start
  double length_m = 0.0;
  Eigen::Vector2d start_D = Eigen::Vector2d::Zero();
  double start_heading_rad = 0.0;  // unwrapped: continuous along the whole route
  double curvature_per_m = 0.0;    // 0 for a line, +-1/radius for an arc
  double speed_limit_mps = 0.0;    // lines: their segment's speed; arcs: the lower neighbour
};

struct RoutePoint {
  Eigen::Vector2d position_D = Eigen::Vector2d::Zero();
  double heading_rad = 0.0;
  double curvature_per_m = 0.0;
};

class TaxiRouteGeometry {
 public:
  // Throws std::invalid_argument (naming the waypoint index and the offending value) for fewer
  // than 2 waypoints, a non-positive or non-finite speed, coincident waypoints, a radius that is
  // not > 0, or fillets that do not fit on a segment.
  TaxiRouteGeometry(const std::vector<TaxiWaypoint>& waypoints, double turn_radius_m);

  const std::vector<RoutePiece>& pieces() const { return pieces_; }
  double length_m() const { return length_m_; }
  // The piece containing `distance_m` (clamped to the route).
  const RoutePiece& piece_at(double distance_m) const;
  RoutePoint point_at(double distance_m) const;

 private:
  std::vector<RoutePiece> pieces_;
  double length_m_ = 0.0;
};

}  // namespace deckloc::sim::motion
