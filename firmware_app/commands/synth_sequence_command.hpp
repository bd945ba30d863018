#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace deckloc::app {

// `deckloc synth-sequence --out DIR [--frames N] [--seed S]` (args after the command name).
int run_synth_sequence_command(const std::vector<std::string>& args, std::ostream& out,
                               std::ostream& err);

}  // namespace deckloc::app
