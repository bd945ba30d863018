#pragma once
#include <memory>

#include "firmware_app/config/config_types.hpp"
#include "hal/devices.hpp"
#include "sim_hal/sim_backend/sim_scenario.hpp"

namespace deckloc::app {

// Opens the backend the config names. Throws std::runtime_error with one clear line (naming the
// file or the missing piece) when it cannot.
std::unique_ptr<hal::Backend> open_backend(const ServiceConfig& cfg);

// The config's sim section and sensor mounts as a simulator scenario (what `backend: sim` runs).
sim::SimScenario sim_scenario_of(const ServiceConfig& cfg);

}  // namespace deckloc::app
