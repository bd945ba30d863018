#pragma once
// Box-against-box contact with libccd's GJK, for "does the taxiing hull touch this object".
#include <Eigen/Geometry>

#include "sim_hal/world/deck_world.hpp"
#include "sim_hal/world/oriented_box.hpp"

namespace deckloc::sim::world {

// The hull box in D when the body is at T_D_B.
OrientedBox hull_box_in_deck(const Eigen::Isometry3d& T_D_B, const HullBox& hull);

// True when the two boxes overlap or touch (GJK on their support functions).
bool boxes_intersect(const OrientedBox& a, const OrientedBox& b);

}  // namespace deckloc::sim::world
