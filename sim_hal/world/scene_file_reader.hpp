#pragma once
// Reads and validates a scene file (format: the header comment of config/scenes/carrier_deck.yaml).
// Any problem throws std::runtime_error with one line "file:line: key.path = 'value': problem".
#include <string>

#include "sim_hal/world/scene_description.hpp"

namespace deckloc::sim::world {

SceneDescription read_scene_file(const std::string& scene_file);

}  // namespace deckloc::sim::world
