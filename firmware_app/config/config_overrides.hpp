#pragma once
// Command-line overrides (`--set key.path=value`), applied to the YAML tree before validation so
// that an overridden value goes through exactly the checks a value in the file does, and an
// override of a key the schema does not have is rejected as an unknown key.
//
// The key path is dot-separated keys; [N] picks an existing entry of a sequence:
//   --set replay.sequence_dir=/data/kitti/00   --set threads[2].priority=70
// The value is parsed as YAML, so "[1, 2, 3]", "true" and "{xyz_m: [0, 0, 1]}" are structured.
// Missing maps on the way are created (the file need not have a `replay:` section).
#include <string>
#include <vector>

#include "firmware_app/config/config_tree.hpp"

namespace deckloc::app {

inline constexpr const char* kOverrideSource = "--set";

// Applies the overrides in order (a later one wins). Throws ConfigError for a malformed override,
// a key path that cannot be followed, or a value that is not valid YAML.
void apply_overrides(const std::vector<std::string>& overrides, ConfigTree& tree);

}  // namespace deckloc::app
