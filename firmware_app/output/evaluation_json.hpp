#pragma once
// The evaluation summary as JSON, the machine-readable twin of the `deckloc eval` table and the
// accuracy section of metrics.json. Figures computed from no data (count 0) are null, never 0,
// so no script mistakes "nothing to measure" for "perfect". Per-pose error series are left out to
// keep metrics.json small; plots take them from the EvaluationSummary itself.
#include <nlohmann/json.hpp>

#include "firmware_app/output/trajectory_evaluation.hpp"

namespace deckloc::app {

nlohmann::json to_json(const EvaluationSummary& summary);

}  // namespace deckloc::app
