#pragma once
// The check the scenario loader runs on a planned taxi path before simulating it.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sim_hal/world/deck_world.hpp"

namespace deckloc::sim {

// The name of the first object the hull touches along the poses (T_D_B), or empty when the
// path is clear.
std::string check_path_clear(const DeckWorld& world, const std::vector<Eigen::Isometry3d>& poses,
                             const HullBox& hull);

}  // namespace deckloc::sim
