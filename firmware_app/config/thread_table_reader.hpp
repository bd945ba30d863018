#pragma once
// Reads the static thread table: a YAML sequence of {name, cpu, priority, trigger, period_ms,
// deadline_ms}, one entry for each task of task_names(), each exactly once. Periodic tasks need a
// period; the others are woken by a sensor or a queue and must not have one.
#include <string>
#include <vector>

#include "firmware_app/config/config_tree.hpp"
#include "firmware_app/config/config_types.hpp"

namespace deckloc::app {

// `table` is the value at key_path (normally "threads"). Throws ConfigError.
std::vector<ThreadConfig> read_thread_table(const ConfigTree& tree, const YAML::Node& table,
                                            const std::string& key_path);

// "acquisition|visual_odometry|...", for messages.
std::string describe_task_names();

}  // namespace deckloc::app
