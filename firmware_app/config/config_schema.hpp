#pragma once
// The schema: which keys exist at each level, their types and ranges (as config_types.hpp
// documents them), and the checks that span several fields. Turns a ConfigTree into the typed,
// validated ServiceConfig.
#include <string>

#include "firmware_app/config/config_tree.hpp"
#include "firmware_app/config/config_types.hpp"

namespace deckloc::app {

// Throws ConfigError on the first problem found.
ServiceConfig read_service_config(const ConfigTree& tree, const std::string& source_file);

}  // namespace deckloc::app
