#pragma once
// metrics.json: the machine-readable account of a run — what was read, dropped and failed, how
// long every task took, and the accuracy where ground truth and an estimate exist.
#include <nlohmann/json.hpp>

#include "firmware_app/config/config_types.hpp"
#include "firmware_app/service/service.hpp"

namespace deckloc::app {

nlohmann::json run_report_to_json(const ServiceConfig& cfg, const std::string& backend_name,
                                  const RunReport& report);

}  // namespace deckloc::app
