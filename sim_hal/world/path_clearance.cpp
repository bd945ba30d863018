#include "sim_hal/world/path_clearance.hpp"

namespace deckloc::sim {

std::string check_path_clear(const DeckWorld& world, const std::vector<Eigen::Isometry3d>& poses,
                             const HullBox& hull) {
  return world.first_collision(poses, hull);
}

}  // namespace deckloc::sim
