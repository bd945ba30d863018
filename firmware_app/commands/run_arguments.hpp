#pragma once
#include <string>
#include <vector>

namespace deckloc::app {

// The arguments `run` and `record` share: [--config FILE] [--set key.path=value]... --out DIR.
struct RunArguments {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir;
};

// Returns an error message naming the bad argument, or empty on success. --out is required.
std::string parse_run_arguments(const std::vector<std::string>& args, RunArguments& a);

}  // namespace deckloc::app
