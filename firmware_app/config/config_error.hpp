#pragma once
// The one exception type of configuration loading and the one shape of its messages, so that every
// problem reads the same way, on one line, wherever it was found:
//   <file>[:<line>]: <key.path>: <problem> (got '<value>'; allowed <range or choices>)
// e.g. "config/kitti.yaml:14: sensors.camera.rate_hz: out of range (got '500'; allowed (0, 240])".
// Values given with --set name "--set" as their file. Parts that do not apply are left out.
#include <optional>
#include <stdexcept>
#include <string>

namespace deckloc::app {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where a value was written: a file and line, or "--set" for a command-line override.
struct Origin {
  std::string source;
  int line = 0;  // 1-based; 0 = no useful line (overrides, the file as a whole)
};

// The parts of one message.
struct ConfigProblem {
  Origin origin;
  std::string key_path;            // empty for problems with a whole file
  std::string problem;             // what is wrong, e.g. "out of range"
  std::optional<std::string> got;  // the value as written; nullopt when there is none (missing key)
  std::string allowed;             // what would be accepted; empty when it goes without saying
};

std::string format_problem(const ConfigProblem& problem);
[[noreturn]] void throw_problem(const ConfigProblem& problem);

}  // namespace deckloc::app
