#include "firmware_app/commands/run_arguments.hpp"

#include <exception>
#include <utility>

#include "firmware_app/config/config_loader.hpp"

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

bool parse_command_arguments(std::string_view command, std::string_view usage, ConfigFlag config,
                             const std::vector<std::string>& args, RunArguments& a,
                             std::ostream& err) {
  std::string problem = parse_run_arguments(args, a);
  // An argument mistake is named before a missing --config: it may be why --config is missing.
  if (problem.empty() && config == ConfigFlag::kRequired && a.config_path.empty()) {
    problem = "--config FILE is required";
  }
  if (problem.empty()) return true;
  err << "deckloc " << command << ": " << problem << "\n" << usage << "\n";
  return false;
}

std::optional<ServiceConfig> load_command_config(std::string_view command, const RunArguments& a,
                                                 std::ostream& err, int& exit_code) {
  try {
    return load_config(a.config_path, a.overrides);
  } catch (const ConfigError& e) {
    err << "deckloc: config error: " << e.what() << "\n";
    exit_code = kCommandExitUsageError;
  } catch (const std::exception& e) {
    err << "deckloc " << command << ": " << e.what() << "\n";
    exit_code = kCommandExitFailure;
  }
  return std::nullopt;
}

CommandStart start_config_command(std::string_view command, std::string_view usage,
                                  const std::vector<std::string>& args, std::ostream& err) {
  CommandStart start;
  if (!parse_command_arguments(command, usage, ConfigFlag::kRequired, args, start.arguments, err)) {
    start.exit_code = kCommandExitUsageError;
    return start;
  }
  std::optional<ServiceConfig> cfg =
      load_command_config(command, start.arguments, err, start.exit_code);
  if (cfg) start.config = std::move(*cfg);
  return start;
}

}  // namespace deckloc::app
