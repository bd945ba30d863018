#pragma once
// The evaluation summary as the compact human-readable table `deckloc eval` prints. Figures with
// no data behind them read "n/a".
#include <ostream>

#include "firmware_app/output/trajectory_evaluation.hpp"

namespace deckloc::app {

void write_evaluation_table(std::ostream& out, const EvaluationSummary& summary);

}  // namespace deckloc::app
