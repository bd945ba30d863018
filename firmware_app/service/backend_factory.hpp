#pragma once
#include <memory>

#include "firmware_app/config/config_types.hpp"
#include "hal/devices.hpp"

namespace deckloc::app {

// Opens the backend the config names. Throws std::runtime_error with one clear line (naming the
// file or the missing piece) when it cannot.
std::unique_ptr<hal::Backend> open_backend(const ServiceConfig& cfg);

}  // namespace deckloc::app
