#pragma once
// The arguments `run`, `record` and `calibrate` share ([--config FILE] [--set key.path=value]...
// --out DIR), and loading the config they name, with the messages and exit codes those commands
// share, so that each command says a mistake the same way.
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "firmware_app/config/config_types.hpp"

namespace deckloc::app {

// The exit codes `deckloc --help` documents for a failed start.
constexpr int kCommandExitFailure = 1;     // a runtime failure
constexpr int kCommandExitUsageError = 2;  // a usage or configuration error

struct RunArguments {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string out_dir;
};

// Returns an error message naming the bad argument, or empty on success. --out is required.
std::string parse_run_arguments(const std::vector<std::string>& args, RunArguments& a);

// Whether a command may run without --config (`run` then uses its embedded default).
enum class ConfigFlag { kOptional, kRequired };

// Parses `args` for `command` (e.g. "record"). On a mistake writes "deckloc <command>: <problem>"
// and then `usage` to err, each on its own line, and returns false: the command then exits with
// kCommandExitUsageError. With ConfigFlag::kRequired a missing --config is such a mistake.
bool parse_command_arguments(std::string_view command, std::string_view usage, ConfigFlag config,
                             const std::vector<std::string>& args, RunArguments& a,
                             std::ostream& err);

// Loads and validates the config `a` names, with its --set overrides. On failure writes one line
// to err and returns nullopt with `exit_code` set: kCommandExitUsageError for a config error
// ("deckloc: config error: <message>"), kCommandExitFailure for any other failure
// ("deckloc <command>: <what>").
std::optional<ServiceConfig> load_command_config(std::string_view command, const RunArguments& a,
                                                 std::ostream& err, int& exit_code);

// What a command that needs nothing between parsing and loading starts with.
struct CommandStart {
  RunArguments arguments;
  ServiceConfig config;
  int exit_code = 0;  // non-zero: the start failed, the message is written; return this code
  bool ok() const { return exit_code == 0; }
};

// parse_command_arguments with --config required, then load_command_config: the start of
// `record` and `calibrate`.
CommandStart start_config_command(std::string_view command, std::string_view usage,
                                  const std::vector<std::string>& args, std::ostream& err);

}  // namespace deckloc::app
