#pragma once
// Loading the service configuration: read once at start-up, validated completely, then frozen
// (DESIGN.md, real-time rules). The steps, each in its own file:
//   config_include    YAML text -> tree, following `include:` (deep merge, cycle check)
//   config_overrides  --set key.path=value applied to the tree
//   config_schema     tree -> ServiceConfig: keys, types, ranges, cross-field checks
//                     (with yaml_field_reader and thread_table_reader)
//   config_writer     ServiceConfig -> YAML (to_yaml)
//
// Every problem is a ConfigError whose message is one line:
//   <file>[:<line>]: <key.path>: <problem> (got '<value>'; allowed <range or choices>)
// where <file> is the file that holds the value (an included file if it came from there) or
// "--set" for an override. YAML syntax errors read "<file>:<line>:<column>: YAML syntax error:
// ...".
#include <string>
#include <vector>

#include "firmware_app/config/config_error.hpp"
#include "firmware_app/config/config_types.hpp"

namespace deckloc::app {

// Reads and validates the whole config. `overrides` are "key.path=value" strings from --set,
// applied to the YAML tree before validation (the value parsed as a YAML scalar or flow node,
// e.g. "[1,2,3]"), so they go through exactly the same validation. Throws ConfigError.
ServiceConfig load_config(const std::string& path, const std::vector<std::string>& overrides);

// Same, from YAML text; source_name is used in messages, and an include is resolved against its
// directory. For tests and embedded defaults.
ServiceConfig load_config_from_string(const std::string& yaml, const std::string& source_name,
                                      const std::vector<std::string>& overrides);

// The effective, validated config written back as YAML (the service stores it in its output
// dir). Every field is written, so loading the text gives back equal values.
std::string to_yaml(const ServiceConfig& cfg);

}  // namespace deckloc::app
