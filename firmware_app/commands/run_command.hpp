#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace deckloc::app {

// `deckloc run [--config FILE] [--set key=value]... --out DIR` (args after "run").
// Exit codes: 0 ok, 1 runtime failure (input, outputs), 2 usage or configuration error.
int run_run_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// Path of the embedded default config (the demo replay until the simulator exists).
std::string default_config_path();

}  // namespace deckloc::app
