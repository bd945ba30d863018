#include "sim_hal/world/convex_polygon.hpp"

#include <algorithm>
#include <cmath>

namespace deckloc::sim::world {
namespace {

// Twice the area below which a polygon counts as degenerate, in m^2 (a 1 mm x 1 mm mark).
constexpr double kMinDoubleAreaM2 = 1e-6;
// Cross products within this of zero are collinear vertices, not a turn the wrong way (m^2).
constexpr double kCollinearCrossM2 = 1e-9;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_double_area(const Polygon2& polygon) {
  double sum = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    sum += cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return sum;
}

}  // namespace

bool orient_convex_counter_clockwise(Polygon2& polygon) {
  if (polygon.size() < 3) return false;
  const double area = signed_double_area(polygon);
  if (std::abs(area) < kMinDoubleAreaM2) return false;
  if (area < 0.0) std::reverse(polygon.begin(), polygon.end());
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d edge = polygon[(i + 1) % n] - polygon[i];
    const Eigen::Vector2d next = polygon[(i + 2) % n] - polygon[(i + 1) % n];
    if (cross(edge, next) < -kCollinearCrossM2) return false;
  }
  return true;
}

bool convex_contains(const Polygon2& ccw_polygon, const Eigen::Vector2d& p) {
  const std::size_t n = ccw_polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = ccw_polygon[i];
    const Eigen::Vector2d& b = ccw_polygon[(i + 1) % n];
    if (cross(b - a, p - a) < 0.0) return false;
  }
  return true;
}

Polygon2 stroke_rectangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width_m) {
  const Eigen::Vector2d along = (b - a).normalized() * (0.5 * width_m);
  const Eigen::Vector2d left(-along.y(), along.x());
  const Eigen::Vector2d start = a - along;
  const Eigen::Vector2d end = b + along;
  return {start - left, end - left, end + left, start + left};
}

Eigen::AlignedBox2d bounds_of(const Polygon2& polygon) {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector2d& p : polygon) box.extend(p);
  return box;
}

}  // namespace deckloc::sim::world
