#pragma once
// Reads and writes the `can:` section (can_config.hpp).
#include <yaml-cpp/yaml.h>

#include "firmware_app/config/can_config.hpp"
#include "firmware_app/config/yaml_field_reader.hpp"

namespace deckloc::app {

void read_can(FieldReader& top, CanConfig& can);
void put_can(YAML::Emitter& out, const CanConfig& can);

}  // namespace deckloc::app
