#include "firmware_app/config/config_error.hpp"

namespace deckloc::app {

namespace {

std::string location_of(const Origin& origin) {
  if (origin.line > 0) return origin.source + ":" + std::to_string(origin.line);
  return origin.source;
}

// "(got 'x'; allowed y)", "(got 'x')", "(allowed y)" or nothing.
std::string details_of(const ConfigProblem& problem) {
  std::string details;
  if (problem.got) details = "got '" + *problem.got + "'";
  if (!problem.allowed.empty()) {
    if (!details.empty()) details += "; ";
    details += "allowed " + problem.allowed;
  }
  return details.empty() ? details : " (" + details + ")";
}

}  // namespace

std::string format_problem(const ConfigProblem& problem) {
  std::string text = location_of(problem.origin) + ": ";
  if (!problem.key_path.empty()) text += problem.key_path + ": ";
  return text + problem.problem + details_of(problem);
}

void throw_problem(const ConfigProblem& problem) { throw ConfigError(format_problem(problem)); }

}  // namespace deckloc::app
