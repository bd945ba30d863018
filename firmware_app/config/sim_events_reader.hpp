#pragma once
// The simulator's scheduled events in `sim:`: faults and mount shifts, each a sequence of maps
// read entry by entry with the same checks as every other key.
#include <string>
#include <vector>

#include "firmware_app/config/config_tree.hpp"
#include "firmware_app/config/config_types.hpp"

namespace deckloc::app {

std::vector<SimFaultConfig> read_sim_faults(const ConfigTree& tree, const YAML::Node& list,
                                            const std::string& key_path);
std::vector<MountShiftConfig> read_mount_shifts(const ConfigTree& tree, const YAML::Node& list,
                                                const std::string& key_path);

}  // namespace deckloc::app
