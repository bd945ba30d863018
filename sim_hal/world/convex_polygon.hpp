#pragma once
// Convex polygons in the deck plane (x, y of frame D). Deck slabs and painted marks are both kept
// as convex pieces so that "is this point inside" is a handful of cross products.
#include <Eigen/Geometry>
#include <vector>

namespace deckloc::sim::world {

using Polygon2 = std::vector<Eigen::Vector2d>;

// Reorders a convex polygon counter-clockwise (seen from +z). Returns false when it has fewer
// than three vertices, no area, or is not convex; the scene reader reports those as errors.
bool orient_convex_counter_clockwise(Polygon2& polygon);

// True when p is inside or on the boundary of a counter-clockwise convex polygon.
bool convex_contains(const Polygon2& ccw_polygon, const Eigen::Vector2d& p);

// The rectangle a straight brush stroke of the given width leaves from a to b, with square caps
// (extended by half the width at both ends) so consecutive strokes of a polyline join without
// notches at the corners. Counter-clockwise.
Polygon2 stroke_rectangle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width_m);

Eigen::AlignedBox2d bounds_of(const Polygon2& polygon);

}  // namespace deckloc::sim::world
