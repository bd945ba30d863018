#pragma once
// The sea as an analytic plane below the deck: no triangles, because it moves with the ship's
// roll, pitch and heave every frame and is unbounded.
#include <cstdint>
#include <optional>

#include "sim_hal/world/deck_world.hpp"

namespace deckloc::sim::world {

// Where the ray origin + t * direction (unit) meets the sea plane for 0 < t <= max_range_m, or
// nullopt. The hit's uv is the water-frame position (x, y minus flow * time), so the wave
// pattern drifts past the deck; object is kNoObject.
std::optional<RayHit> intersect_sea(const SeaSurface& sea, const Eigen::Vector3d& origin_D,
                                    const Eigen::Vector3d& direction_D, double max_range_m,
                                    std::uint16_t sea_material);

}  // namespace deckloc::sim::world
