#include "firmware_app/commands/run_arguments.hpp"

namespace deckloc::app {

std::string parse_run_arguments(const std::vector<std::string>& args, RunArguments& a) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    if (flag != "--config" && flag != "--set" && flag != "--out") {
      return "unknown argument '" + flag + "'";
    }
    if (i + 1 >= args.size()) return flag + " needs a value";
    const std::string& v = args[++i];
    if (flag == "--config") a.config_path = v;
    if (flag == "--set") a.overrides.push_back(v);
    if (flag == "--out") a.out_dir = v;
  }
  if (a.out_dir.empty()) return "--out DIR is required";
  return {};
}

}  // namespace deckloc::app
