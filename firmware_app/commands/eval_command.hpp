#pragma once
// `deckloc eval`: compares an estimated trajectory with ground truth (both TUM files) and prints
// association counts, ATE and RPE as a table or JSON, optionally also writing the JSON to a file.
#include <ostream>
#include <string>
#include <vector>

namespace deckloc::app {

inline constexpr int kEvalExitOk = 0;
// A file could not be read or written, or no estimate pose matched the ground truth in time.
inline constexpr int kEvalExitFailure = 1;
inline constexpr int kEvalExitUsage = 2;  // bad command line

// `args` are the arguments after "eval":
//   --gt FILE --est FILE [--json FILE] [--format text|json] [--segment-length M]...
//   [--max-time-diff S] | --help
// Results go to `out`; errors, warnings and usage to `err`.
int run_eval_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace deckloc::app
